"""One step of ADHDP(lambda) and HDP(lambda) in NumPy, independent of the Rust learner: the networks
of the paper (a 4-N-1 actor, a critic over the scaled state and the action or the state alone, HDP's
5-N-4 model network), the eligibility trace of eq. 19-20 in its three kinds, both critic rules, the
inner training loops and their stop rules, Si & Wang's renormalisation and the offline forward view
of eq. 17-18. The learner's state comes in and goes out as the Rust learner serializes it (serde
JSON: nalgebra matrices as flat column-major arrays); exploration noise is left out (sigma = 0), so
no random stream is needed.

`step(state, x, r)` returns (new state, report) for a state of the form {"Adhdp<N>": {...}} or
{"Hdp<N>": {...}}."""

import copy

import numpy as np

# --- serde's shapes -------------------------------------------------------------------------------


def mat(flat, rows, cols):
    """An nalgebra matrix from its column-major storage."""
    return np.array(flat, dtype=float).reshape(cols, rows).T


def flat(m):
    return list(np.asarray(m, dtype=float).T.reshape(-1))


class Net:
    """Two layers: hidden weights w1 (N x I) and biases b1, output weights w2 (O x N or N) and
    biases b2; the same shape serves a gradient or a trace."""

    def __init__(self, w1, b1, w2, b2):
        self.w1, self.b1, self.w2, self.b2 = (np.array(v, dtype=float) for v in (w1, b1, w2, b2))

    def copy(self):
        return Net(self.w1, self.b1, self.w2, self.b2)

    def zeros_like(self):
        return Net(*(np.zeros_like(v) for v in (self.w1, self.b1, self.w2, self.b2)))

    def parts(self):
        return [self.w1, self.b1, self.w2, self.b2]

    def add(self, k, d, biases):
        self.w1 = self.w1 + k * d.w1
        self.w2 = self.w2 + k * d.w2
        if biases:
            self.b1 = self.b1 + k * d.b1
            self.b2 = self.b2 + k * d.b2

    def dot(self, other):
        return sum(float(np.sum(a * b)) for a, b in zip(self.parts(), other.parts(), strict=True))

    def renormalize(self, threshold):
        """Si & Wang: each layer (weights and biases together) is divided by its largest magnitude
        when that exceeds the threshold."""
        for w, b in (("w1", "b1"), ("w2", "b2")):
            largest = max(float(np.max(np.abs(getattr(self, w)))), float(np.max(np.abs(getattr(self, b)))))
            if largest > threshold:
                setattr(self, w, getattr(self, w) / largest)
                setattr(self, b, getattr(self, b) / largest)


def load_net(d, n, n_in, n_out):
    w2 = mat(d["w2"], n_out, n) if n_out > 1 else np.array(d["w2"], dtype=float)
    b2 = np.array(d["b2"], dtype=float) if n_out > 1 else float(d["b2"])
    return Net(mat(d["w1"], n, n_in), d["b1"], w2, b2)


def store_net(net, n_out):
    return {
        "w1": flat(net.w1),
        "b1": list(net.b1),
        "w2": flat(net.w2) if n_out > 1 else list(net.w2),
        "b2": list(net.b2) if n_out > 1 else float(net.b2),
    }


# --- networks -------------------------------------------------------------------------------------


def activation(kind, z):
    """The value and the derivative: (1 - e^-z) / (1 + e^-z) or tanh(z)."""
    z = np.asarray(z, dtype=float)
    if kind == "bipolar_sigmoid":
        t = np.exp(-np.abs(np.minimum(np.abs(z), 40.0)))
        y = np.copysign((1.0 - t) / (1.0 + t), z)
        return y, 0.5 * (1.0 - y * y)
    y = np.tanh(z)
    return y, 1.0 - y * y


def actor_forward(kind, a, x):
    h, dh = activation(kind, a.w1 @ x + a.b1)
    u, du = activation(kind, a.w2 @ h + a.b2)
    return {"u": float(u), "h": h, "dh": dh, "du": float(du)}


def actor_gradient(a, p, x):
    dz1 = (a.w2 * p["du"]) * p["dh"]
    return Net(np.outer(dz1, x), dz1, p["h"] * p["du"], p["du"])


def critic_forward(kind, c, inp):
    g, dg = activation(kind, c.w1 @ inp + c.b1)
    return {"j": float(c.w2 @ g + c.b2), "input": np.array(inp, dtype=float), "g": g, "dg": dg}


def critic_gradient(c, p):
    dz = c.w2 * p["dg"]
    return Net(np.outer(dz, p["input"]), dz, p["g"], 1.0)


def critic_d_input(c, p):
    return c.w1.T @ (c.w2 * p["dg"])


def model_forward(kind, m, x, v):
    inp = np.append(x, v)
    h, dh = activation(kind, m.w1 @ inp + m.b1)
    return {"out": m.w2 @ h + m.b2, "input": inp, "h": h, "dh": dh}


def model_error_gradient(m, p, e):
    dz = (m.w2.T @ e) * p["dh"]
    return Net(np.outer(dz, p["input"]), dz, np.outer(e, p["h"]), e)


def model_d_torque(m, p):
    return m.w2 @ (m.w1[:, 4] * p["dh"])


# --- training -------------------------------------------------------------------------------------


def stop_done(rule, e, threshold):
    return 0.5 * e * e < threshold if rule == "half_square" else abs(e) < threshold


def train_until(rule, most, threshold, e, cycle):
    """While fewer than `most` cycles ran and `e` has not passed the threshold: e = cycle(k, e)."""
    k = 0
    while k < most and not stop_done(rule, e, threshold):
        e = cycle(k, e)
        k += 1
        if not np.isfinite(e):
            break
    return e, k


def next_trace(trace, decay, grad, kind, lr_c):
    """(gamma lambda e(t-1), e(t)) of eq. 20 and its replacing and dutch variants; with lambda = 0
    the trace is the gradient."""
    if decay == 0.0:
        return trace, grad.copy()
    decayed = Net(*(decay * p for p in trace.parts()))
    if kind == "accumulating":
        nxt = Net(*(d + g for d, g in zip(decayed.parts(), grad.parts(), strict=True)))
    elif kind == "replacing":
        nxt = Net(*(np.where(np.abs(g) >= np.abs(d), g, d) for d, g in zip(decayed.parts(), grad.parts(), strict=True)))
    else:
        k = 1.0 - lr_c * decayed.dot(grad)
        nxt = Net(*(d + k * g for d, g in zip(decayed.parts(), grad.parts(), strict=True)))
    return decayed, nxt


def critic_move(net, cfg, k, cycle, trace, grad, decayed, decay):
    mode = cfg["trace_cycles"]
    if cycle == 0 or mode == "frozen":
        net.add(k, trace, cfg["biases"])
    elif mode == "first_cycle_only" or decay == 0.0:
        net.add(k, grad, cfg["biases"])
    else:
        net.add(k, Net(*(g + d for g, d in zip(grad.parts(), decayed.parts(), strict=True))), cfg["biases"])
    if cfg["critic_renorm"] > 0:
        net.renormalize(cfg["critic_renorm"])


def train_critic(c, cfg, lr_c, inp, r, failure, rep):
    """The critic's update at this step's input; returns its pass there after training (or None)."""
    kind, gamma = cfg["activation"], cfg["gamma"]
    decay = gamma * cfg["lambda"]
    terminal_zero = failure and cfg["failure_value"] == "zero"
    if cfg["critic_rule"] == "temporal_difference" and c["prev_input"] is not None:
        prev = c["prev_input"]

        def target(net):
            return r + (0.0 if terminal_zero else gamma * critic_forward(kind, net, inp)["j"])

        pas = critic_forward(kind, c["net"], prev)
        grad = critic_gradient(c["net"], pas)
        decayed, trace = next_trace(c["trace"], decay, grad, cfg["trace_kind"], lr_c)
        state = {"pass": pas, "grad": grad}

        def cycle(k, delta):
            if k > 0 and cfg["trace_cycles"] != "frozen":
                state["grad"] = critic_gradient(c["net"], state["pass"])
            critic_move(c["net"], cfg, lr_c * delta, k, trace, state["grad"], decayed, decay)
            state["pass"] = critic_forward(kind, c["net"], prev)
            return target(c["net"]) - state["pass"]["j"]

        rep["e_c"], rep["critic_cycles"] = train_until(
            cfg["stop_rule"], cfg["Nc"], cfg["Tc"], target(c["net"]) - pas["j"], cycle
        )
        c["trace"] = trace
        return None
    j_prev = c["j_prev"]
    gain = gamma if cfg["gamma_in_critic_gradient"] else 1.0

    def value(net):
        return None if terminal_zero else critic_forward(kind, net, inp)

    def gradient(net, pas):
        return critic_gradient(net, pas) if pas is not None else c["net"].zeros_like()

    def j_of(pas):
        return 0.0 if pas is None else pas["j"]

    pas = value(c["net"])
    grad = gradient(c["net"], pas)
    decayed, trace = next_trace(c["trace"], decay, grad, cfg["trace_kind"], lr_c)
    state = {"pass": pas, "grad": grad}

    def cycle(k, e_c):
        if k > 0 and cfg["trace_cycles"] != "frozen":
            state["grad"] = gradient(c["net"], state["pass"])
        critic_move(c["net"], cfg, -lr_c * e_c * gain, k, trace, state["grad"], decayed, decay)
        state["pass"] = value(c["net"])
        return r + gamma * j_of(state["pass"]) - j_prev

    rep["e_c"], rep["critic_cycles"] = train_until(
        cfg["stop_rule"], cfg["Nc"], cfg["Tc"], r + gamma * j_of(pas) - j_prev, cycle
    )
    c["trace"] = trace
    return state["pass"]


def forward_view(c, cfg, r):
    """Eq. 17-18 offline: the recorded trial's values fitted to their lambda-returns, last first."""
    kind, gamma, lam = cfg["activation"], cfg["gamma"], cfg["lambda"]
    fv = cfg["forward_view"]
    record = c["record"]
    for _ in range(fv["forward_view_passes"]):
        g_next, j_next = r, 0.0
        for k in range(len(record) - 1, -1, -1):
            target = r if k + 1 == len(record) else gamma * ((1 - lam) * j_next + lam * g_next)
            pas = critic_forward(kind, c["net"], record[k])
            c["net"].add(fv["forward_view_rate"] * (target - pas["j"]), critic_gradient(c["net"], pas), cfg["biases"])
            if cfg["critic_renorm"] > 0:
                c["net"].renormalize(cfg["critic_renorm"])
            g_next, j_next = target, pas["j"]
    c["record"] = []


def sign(v):
    return 1.0 if v > 0 else -1.0


def schedule_next(s, rate):
    if rate < s["lr_threshold"]:
        return rate
    lowered = rate - s["lr_decrement"]
    return s["lr_floor"] if lowered < s["lr_threshold"] else lowered


def after_step(progress, cfg, failure):
    """The trial bookkeeping of the step (the stuck rule is left out: off in these checks)."""
    if failure:
        progress["trial"] += 1
        progress["trial_steps"] = 0
        progress["settled"] = False
        if cfg["schedule"]["lr_reset_each_trial"]:
            progress["lr_c"], progress["lr_a"] = cfg["schedule"]["lc0"], cfg["schedule"]["la0"]
            progress["schedule_steps"] = 0
        return
    progress["trial_steps"] += 1
    progress["schedule_steps"] += 1
    s = cfg["schedule"]
    if s["lr_every"] > 0 and progress["schedule_steps"] % s["lr_every"] == 0:
        progress["lr_c"] = schedule_next(s, progress["lr_c"])
        progress["lr_a"] = schedule_next(s, progress["lr_a"])


def settled_now(progress, cfg):
    if cfg["settle_steps"] > 0 and progress["trial_steps"] >= cfg["settle_steps"]:
        progress["settled"] = True
    return progress["settled"]


# --- the two learners -----------------------------------------------------------------------------


def adhdp_step(s, n, x, r):
    cfg = s["cfg"]
    kind, biases = cfg["activation"], cfg["biases"]
    assert cfg["exploration"]["explore_sigma"] == 0 and not cfg["stuck"]["stuck_reinit"]
    scale = cfg["input_scale"]
    xs = np.array(x) / np.array([scale["scale_q1"], scale["scale_dq1"], scale["scale_q2"], scale["scale_dq2"]])
    failure = r < 0
    actor = load_net(s["actor"], n, 4, 1)
    c = critic_state(s["critic"], n, 5)
    progress = s["progress"]
    rep = {"e_c": 0.0, "e_a": 0.0, "critic_cycles": 0, "actor_cycles": 0}
    rep["settled"] = settled_now(progress, cfg)

    def critic_u(u):
        return u if cfg["critic_action"] == "continuous" else sign(u)

    pa = actor_forward(kind, actor, xs)
    u, j = pa["u"], None
    if cfg["learning"]:
        if c["j_prev"] is not None:
            pc = train_critic(c, cfg, progress["lr_c"], np.append(xs, critic_u(pa["u"])), r, failure, rep)
            if not failure and not rep["settled"]:
                if cfg["actor_rule"] == "compare":
                    net = c["net"]
                    better = (
                        1.0
                        if critic_forward(kind, net, np.append(xs, 1.0))["j"]
                        >= critic_forward(kind, net, np.append(xs, -1.0))["j"]
                        else -1.0
                    )
                    k = 0
                    while k < cfg["Na"] and pa["u"] * better <= cfg["compare_margin"]:
                        actor.add(-progress["lr_a"] * (pa["u"] - better), actor_gradient(actor, pa, xs), biases)
                        if cfg["actor_renorm"] > 0:
                            actor.renormalize(cfg["actor_renorm"])
                        k += 1
                        pa = actor_forward(kind, actor, xs)
                        if not np.isfinite(pa["u"]):
                            break
                    rep["e_a"], rep["actor_cycles"], u = pa["u"] - better, k, pa["u"]
                else:
                    assert cfg["actor_rule"] == "gradient"
                    state = {"pa": pa, "pc": pc or critic_forward(kind, c["net"], np.append(xs, critic_u(pa["u"])))}

                    def cycle(_, e_a):
                        net = c["net"]
                        p = state["pc"]
                        d_j_d_u = float((net.w2 * p["dg"]) @ net.w1[:, 4])
                        actor.add(-progress["lr_a"] * e_a * d_j_d_u, actor_gradient(actor, state["pa"], xs), biases)
                        if cfg["actor_renorm"] > 0:
                            actor.renormalize(cfg["actor_renorm"])
                        state["pa"] = actor_forward(kind, actor, xs)
                        state["pc"] = critic_forward(kind, net, np.append(xs, critic_u(state["pa"]["u"])))
                        return state["pc"]["j"] - cfg["Uc"]

                    rep["e_a"], rep["actor_cycles"] = train_until(
                        cfg["stop_rule"], cfg["Na"], cfg["Ta"], state["pc"]["j"] - cfg["Uc"], cycle
                    )
                    u, j = state["pa"]["u"], state["pc"]["j"]
        if failure and cfg["forward_view"]["forward_view"]:
            forward_view(c, cfg, r)
    if j is None:
        j = critic_forward(kind, c["net"], np.append(xs, critic_u(u)))["j"]
    rep["u"], rep["j"], rep["tau"] = u, j, cfg["tau_max"] if u > 0 else -cfg["tau_max"]
    finish(c, cfg, progress, failure, j, np.append(xs, critic_u(u)))
    out = copy.deepcopy(s)
    out["actor"] = store_net(actor, 1)
    out["critic"] = critic_store(c)
    out["progress"] = progress
    return out, rep


def hdp_step(s, n, x, r):
    cfg = s["cfg"]
    kind, biases = cfg["activation"], cfg["biases"]
    assert cfg["exploration"]["explore_sigma"] == 0 and not cfg["stuck"]["stuck_reinit"]
    m_cfg = cfg["model_network"]
    scale = cfg["input_scale"]
    xs = np.array(x) / np.array([scale["scale_q1"], scale["scale_dq1"], scale["scale_q2"], scale["scale_dq2"]])
    failure = r < 0
    actor = load_net(s["actor"], n, 4, 1)
    model = load_net(s["model"], n, 5, 4)
    c = critic_state(s["critic"], n, 4)
    progress = s["progress"]
    rep = {"e_c": 0.0, "e_a": 0.0, "critic_cycles": 0, "actor_cycles": 0, "e_m": 0.0}
    increment = m_cfg["model_target"] == "increment"
    if s["previous"] is not None:
        before, v = np.array(s["previous"][0]), s["previous"][1]
        target = xs - before if increment else xs
        e = model_forward(kind, model, before, v)["out"] - target
        rep["e_m"] = float(np.linalg.norm(e))
        if cfg["learning"]:
            k = 0
            while k < m_cfg["Nm"] and 0.5 * float(e @ e) >= m_cfg["Tm"] and np.all(np.isfinite(e)):
                p = model_forward(kind, model, before, v)
                model.add(-m_cfg["lm"], model_error_gradient(model, p, e), biases)
                e = model_forward(kind, model, before, v)["out"] - target
                k += 1
    rep["settled"] = settled_now(progress, cfg)
    pa = actor_forward(kind, actor, xs)
    u = pa["u"]

    def value(u):
        v = u if m_cfg["model_action"] == "surrogate" else sign(u)
        mp = model_forward(kind, model, xs, v)
        nxt = xs + mp["out"] if increment else mp["out"]
        pc = critic_forward(kind, c["net"], nxt)
        return pc["j"], float(critic_d_input(c["net"], pc) @ model_d_torque(model, mp))

    if cfg["learning"]:
        if c["j_prev"] is not None:
            train_critic(c, cfg, progress["lr_c"], xs, r, failure, rep)
            if not failure and not rep["settled"]:
                state = {"pa": pa, "value": value(pa["u"])}

                def cycle(_, e_a):
                    gradient = actor_gradient(actor, state["pa"], xs)
                    actor.add(-progress["lr_a"] * e_a * state["value"][1], gradient, biases)
                    if cfg["actor_renorm"] > 0:
                        actor.renormalize(cfg["actor_renorm"])
                    state["pa"] = actor_forward(kind, actor, xs)
                    state["value"] = value(state["pa"]["u"])
                    return state["value"][0] - cfg["Uc"]

                rep["e_a"], rep["actor_cycles"] = train_until(
                    cfg["stop_rule"], cfg["Na"], cfg["Ta"], state["value"][0] - cfg["Uc"], cycle
                )
                u = state["pa"]["u"]
        if failure and cfg["forward_view"]["forward_view"]:
            forward_view(c, cfg, r)
    j = critic_forward(kind, c["net"], xs)["j"]
    tau = cfg["tau_max"] if u > 0 else -cfg["tau_max"]
    rep["u"], rep["j"], rep["tau"] = u, j, tau
    finish(c, cfg, progress, failure, j, xs)
    out = copy.deepcopy(s)
    out["actor"] = store_net(actor, 1)
    out["model"] = store_net(model, 4)
    out["critic"] = critic_store(c)
    out["previous"] = None if failure else [list(xs), tau / cfg["tau_max"]]
    out["progress"] = progress
    return out, rep


def critic_state(d, n, n_in):
    return {
        "net": load_net(d["net"], n, n_in, 1),
        "trace": load_net(d["trace"], n, n_in, 1),
        "j_prev": d["j_prev"],
        "prev_input": None if d["prev_input"] is None else np.array(d["prev_input"], dtype=float),
        "record": [np.array(v, dtype=float) for v in d["record"]],
    }


def critic_store(c):
    return {
        "net": store_net(c["net"], 1),
        "trace": store_net(c["trace"], 1),
        "j_prev": c["j_prev"],
        "prev_input": None if c["prev_input"] is None else list(c["prev_input"]),
        "record": [list(v) for v in c["record"]],
    }


def finish(c, cfg, progress, failure, j, inp):
    """The end of a step: at a failure the trial's memory goes, else J(t) and the input become the
    next step's J(t-1) and previous input (and the forward view records the input)."""
    progress["counters"]["steps"] += 1
    if failure:
        c["trace"] = c["net"].zeros_like()
        c["j_prev"], c["prev_input"], c["record"] = None, None, []
    else:
        c["j_prev"], c["prev_input"] = j, np.array(inp, dtype=float)
        if cfg["forward_view"]["forward_view"] and cfg["learning"]:
            c["record"].append(np.array(inp, dtype=float))
    after_step(progress, cfg, failure)


def step(state, x, r):
    """One step of the learner `state` (serde JSON of AnyLearner) at state x and reward r."""
    ((variant, inner),) = state.items()
    inner = copy.deepcopy(inner)
    if variant.startswith("Adhdp"):
        out, rep = adhdp_step(inner, int(variant[5:]), x, r)
    elif variant.startswith("Hdp"):
        out, rep = hdp_step(inner, int(variant[3:]), x, r)
    else:
        raise ValueError(f"no reference for {variant}")
    return {variant: out}, rep
