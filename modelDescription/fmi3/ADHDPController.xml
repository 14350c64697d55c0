<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ADHDPController" instantiationToken="{d8afb301-7dc5-56ce-ba19-3f02ba22e1d8}" description="Learning controller with bang-bang (or continuous) torque output, trained online from the plant's state and reward: ADHDP(lambda) (action-dependent heuristic dynamic programming with an eligibility-trace critic), HDP(lambda) (a model network) or model_lqr (a linear model by recursive least squares and its discrete LQR), chosen by the algorithm parameter" author="pendubot-adhdp" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi-layer 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="ADHDPController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="1/rad2">
      <BaseUnit rad="-2"/>
    </Unit>
    <Unit name="s2/rad2">
      <BaseUnit s="2" rad="-2"/>
    </Unit>
    <Unit name="1/(N.m)2">
      <BaseUnit kg="-2" m="-4" s="4"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="rad, shown in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s, shown in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="N.m/rad" unit="N.m/rad"/>
    <Float64Type name="N.m.s/rad" unit="N.m.s/rad"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="1/rad2" unit="1/rad2"/>
    <Float64Type name="s2/rad2" unit="s2/rad2"/>
    <Float64Type name="1/(N.m)2" unit="1/(N.m)2"/>
    <EnumerationType name="Algorithm">
      <Item name="adhdp" value="0" description="ADHDP(lambda): critic J(x, u), actor through dJ/du; lambda = 0 is ADHDP"/>
      <Item name="hdp" value="1" description="HDP(lambda): critic J(x), a model network, actor through J(model(x, u))"/>
      <Item name="model_lqr" value="2" description="a linear model by recursive least squares and its discrete LQR, re-solved online"/>
    </EnumerationType>
    <EnumerationType name="Activation">
      <Item name="bipolar_sigmoid" value="0" description="(1 - e^-z)/(1 + e^-z)"/>
      <Item name="tanh" value="1" description="tanh(z), the same curve as the bipolar sigmoid of 2z"/>
    </EnumerationType>
    <EnumerationType name="StopRule">
      <Item name="half_square" value="0" description="E = e^2/2 &lt; T, Si &amp; Wang"/>
      <Item name="absolute" value="1" description="|e| &lt; T, the paper"/>
    </EnumerationType>
    <EnumerationType name="TraceCycles">
      <Item name="refresh" value="0" description="refreshed gradient each cycle"/>
      <Item name="frozen" value="1" description="the first cycle's trace, unchanged"/>
      <Item name="first_cycle_only" value="2" description="the trace in the first cycle only"/>
    </EnumerationType>
    <EnumerationType name="FailureValue">
      <Item name="critic" value="0" description="the critic's output"/>
      <Item name="zero" value="1" description="0, the value of the terminal state"/>
    </EnumerationType>
    <EnumerationType name="CriticRule">
      <Item name="through_current" value="0" description="through J(t) as eq. 19-20 print it, Si &amp; Wang"/>
      <Item name="temporal_difference" value="1" description="J(t-1) toward r + gamma J(t)"/>
    </EnumerationType>
    <EnumerationType name="CriticAction">
      <Item name="continuous" value="0" description="the actor's continuous u"/>
      <Item name="applied" value="1" description="the applied action +-1"/>
    </EnumerationType>
    <EnumerationType name="ActorRule">
      <Item name="gradient" value="0" description="gradient of J - Uc through dJ/du, eq. 3 and 5"/>
      <Item name="compare" value="1" description="toward the better of J(x, +1) and J(x, -1)"/>
      <Item name="random_sign" value="2" description="dJ/du with a random sign, a diagnostic control"/>
    </EnumerationType>
    <EnumerationType name="TraceKind">
      <Item name="accumulating" value="0" description="eq. 20"/>
      <Item name="replacing" value="1" description="each weight's trace: the gradient where it is at least the decayed trace in size"/>
      <Item name="dutch" value="2" description="the decayed trace plus (1 - lc e . grad) grad, van Seijen &amp; Sutton"/>
    </EnumerationType>
    <EnumerationType name="ModelAction">
      <Item name="surrogate" value="0" description="the model's torque input tau_max u, a smooth surrogate of the bang-bang torque"/>
      <Item name="applied" value="1" description="the model at the applied torque, straight through the sign"/>
    </EnumerationType>
    <EnumerationType name="ModelTarget">
      <Item name="increment" value="0" description="the scaled change of the state over the step"/>
      <Item name="next_state" value="1" description="the scaled next state"/>
    </EnumerationType>
    <EnumerationType name="LqrExplore">
      <Item name="random_surface" value="0" description="tau_max sign(w . x) with w drawn at each trial start"/>
      <Item name="random_sign" value="1" description="a random torque sign at each step"/>
    </EnumerationType>
    <EnumerationType name="Actuation">
      <Item name="bang_bang" value="0" description="tau_max sign(u): +tau_max if u &gt; 0, else -tau_max"/>
      <Item name="continuous" value="1" description="tau_max u, saturated at +-tau_max (model_lqr: the saturated -Kx)"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, trial starts and ends, termination, saved and restored states"/>
    <Category name="logStatusWarning" description="Messages of calls that return a Warning status"/>
    <Category name="logStatusDiscard" description="Messages of calls that return a Discard status"/>
    <Category name="logStatusError" description="Messages of calls that return an Error status: what was wrong and how to fix it"/>
    <Category name="logStatusFatal" description="Messages of calls that return a Fatal status"/>
    <Category name="logAll" description="Every category above and the model's own"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="65535" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="q1" valueReference="0" description="Plant state: angle of link 1 from upright" causality="input" variability="continuous" declaredType="rad, shown in deg" start="0"/>
    <Float64 name="dq1" valueReference="1" description="Plant state: angular velocity of link 1" causality="input" variability="continuous" declaredType="rad/s, shown in deg/s" start="0"/>
    <Float64 name="q2" valueReference="2" description="Plant state: angle of link 2 relative to link 1" causality="input" variability="continuous" declaredType="rad, shown in deg" start="0"/>
    <Float64 name="dq2" valueReference="3" description="Plant state: angular velocity of link 2" causality="input" variability="continuous" declaredType="rad/s, shown in deg/s" start="0"/>
    <Float64 name="r" valueReference="4" description="Reward from the plant: 0, or -1 at a failure (ends the trial)" causality="input" variability="discrete" min="-1" max="0" start="0"/>
    <Boolean name="save_weights" valueReference="5" description="Set true to save the weights to weights_file at the next step (on the rising edge)" causality="input" variability="discrete" start="false"/>
    <Float64 name="u" valueReference="6" description="Continuous action before the sign: the action network's output in (-1, 1) after this step's training (adhdp, hdp), -Kx/tau_max (model_lqr)" causality="output" variability="discrete" initial="exact" start="0"/>
    <Float64 name="tau" valueReference="7" description="Torque: +tau_max if u &gt; 0, else -tau_max (actuation = bang_bang), or tau_max u within +-tau_max (continuous); 0 before the first step" causality="output" variability="discrete" initial="exact" declaredType="N.m" start="0"/>
    <Float64 name="J" valueReference="8" description="Critic output J(t): the estimated discounted sum of rewards to come (model_lqr: -x'Xx)" causality="output" variability="discrete" initial="exact" start="0"/>
    <Float64 name="e_c" valueReference="9" description="Critic error r + gamma J(t) - J(t-1) after the last critic cycle" causality="output" variability="discrete" initial="exact" start="0"/>
    <Float64 name="e_a" valueReference="10" description="Actor error J(t) - Uc after the last actor cycle" causality="output" variability="discrete" initial="exact" start="0"/>
    <Int32 name="trial" valueReference="11" description="Trial the learner is in: 1 for the first, +1 after each failure" causality="output" variability="discrete" initial="exact" min="0" start="1"/>
    <Int32 name="critic_cycles" valueReference="12" description="Critic training cycles used in this step" causality="output" variability="discrete" initial="exact" min="0" start="0"/>
    <Int32 name="actor_cycles" valueReference="13" description="Actor training cycles used in this step" causality="output" variability="discrete" initial="exact" min="0" start="0"/>
    <Float64 name="lr_c" valueReference="14" description="Critic learning rate for the next step" causality="output" variability="discrete" initial="exact" start="0.3"/>
    <Float64 name="lr_a" valueReference="15" description="Actor learning rate for the next step" causality="output" variability="discrete" initial="exact" start="0.3"/>
    <Int32 name="divergences" valueReference="16" description="Steps whose training went non-finite and was rolled back" causality="output" variability="discrete" initial="exact" min="0" start="0"/>
    <Int32 name="reinitializations" valueReference="17" description="Weight re-initialisations by the stuck rule" causality="output" variability="discrete" initial="exact" min="0" start="0"/>
    <Float64 name="e_m" valueReference="18" description="The model's prediction error on the last transition, before learning from it, in the networks' input scaling (hdp, model_lqr; 0 without a model)" causality="output" variability="discrete" initial="exact" start="0"/>
    <Boolean name="settled" valueReference="19" description="The actor is settled (settle_steps): it trains again after the next failure" causality="output" variability="discrete" initial="exact" start="false"/>
    <Int32 name="designs" valueReference="20" description="model_lqr: gains designed from a fitted model" causality="output" variability="discrete" initial="exact" min="0" start="0"/>
    <Int32 name="kept_gains" valueReference="21" description="model_lqr: gain updates refused (singular regressor, model not stabilizable, Riccati failure), the last good gain kept" causality="output" variability="discrete" initial="exact" min="0" start="0"/>
    <Float64 name="gain_q1" valueReference="22" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its q1 entry (0 before the first model)" causality="output" variability="discrete" initial="exact" declaredType="N.m/rad" start="0"/>
    <Float64 name="gain_dq1" valueReference="23" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its dq1 entry (0 before the first model)" causality="output" variability="discrete" initial="exact" declaredType="N.m.s/rad" start="0"/>
    <Float64 name="gain_q2" valueReference="24" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its q2 entry (0 before the first model)" causality="output" variability="discrete" initial="exact" declaredType="N.m/rad" start="0"/>
    <Float64 name="gain_dq2" valueReference="25" description="model_lqr: the gain K in use, tau = tau_max sign(-K x), its dq2 entry (0 before the first model)" causality="output" variability="discrete" initial="exact" declaredType="N.m.s/rad" start="0"/>
    <Enumeration name="algorithm" valueReference="26" description="Learner: ADHDP(lambda) (lambda = 0 is ADHDP), HDP(lambda) with a model network, or a linear model's LQR re-solved online" causality="parameter" variability="fixed" initial="exact" declaredType="Algorithm" start="0"/>
    <Float64 name="lambda" valueReference="27" description="Eligibility-trace decay lambda (0: plain ADHDP)" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.85"/>
    <Float64 name="gamma" valueReference="28" description="Discount factor gamma" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.85"/>
    <Int32 name="n_hidden" valueReference="29" description="Hidden neurons of every network (structural)" causality="parameter" variability="fixed" initial="exact" min="1" max="16" start="6"/>
    <Enumeration name="activation" valueReference="30" description="Activation of the hidden layers of the actor and critic" causality="parameter" variability="fixed" initial="exact" declaredType="Activation" start="0"/>
    <Boolean name="biases" valueReference="31" description="Biases in the hidden layers and outputs" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="init_range" valueReference="32" description="Initial weights uniform in [-init_range, init_range)" causality="parameter" variability="fixed" initial="exact" min="0" start="1"/>
    <Float64 name="scale_q1" valueReference="33" description="Input scaling of q1: the networks see q1 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.6981317007977318"/>
    <Float64 name="scale_dq1" valueReference="34" description="Input scaling of dq1: the networks see dq1 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="4.1887902047863905"/>
    <Float64 name="scale_q2" valueReference="35" description="Input scaling of q2: the networks see q2 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.20943951023931956"/>
    <Float64 name="scale_dq2" valueReference="36" description="Input scaling of dq2: the networks see dq2 divided by this; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="4.1887902047863905"/>
    <Int32 name="Nc" valueReference="37" description="Maximum critic training cycles per step" causality="parameter" variability="fixed" initial="exact" min="0" max="10000" start="50"/>
    <Float64 name="Tc" valueReference="38" description="Critic stop threshold (see stop_rule)" causality="parameter" variability="fixed" initial="exact" min="0" start="0.05"/>
    <Int32 name="Na" valueReference="39" description="Maximum actor training cycles per step" causality="parameter" variability="fixed" initial="exact" min="0" max="10000" start="100"/>
    <Float64 name="Ta" valueReference="40" description="Actor stop threshold (see stop_rule)" causality="parameter" variability="fixed" initial="exact" min="0" start="0.005"/>
    <Float64 name="Uc" valueReference="41" description="Desired ultimate objective of the actor error J - Uc" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Enumeration name="stop_rule" valueReference="42" description="Inner-loop stop rule: when a critic or actor cycle loop stops before its Nc or Na cycles" causality="parameter" variability="fixed" initial="exact" declaredType="StopRule" start="0"/>
    <Float64 name="lc0" valueReference="43" description="Initial critic learning rate" causality="parameter" variability="fixed" initial="exact" min="0" start="0.3"/>
    <Float64 name="la0" valueReference="44" description="Initial actor learning rate" causality="parameter" variability="fixed" initial="exact" min="0" start="0.3"/>
    <Float64 name="lr_decrement" valueReference="45" description="Subtracted from both learning rates every lr_every steps" causality="parameter" variability="fixed" initial="exact" min="0" start="0.05"/>
    <Int32 name="lr_every" valueReference="46" description="Steps between learning-rate decrements (0: constant rates)" causality="parameter" variability="fixed" initial="exact" min="0" start="5"/>
    <Float64 name="lr_threshold" valueReference="47" description="A rate that falls below this is set to lr_floor" causality="parameter" variability="fixed" initial="exact" min="0" start="0.01"/>
    <Float64 name="lr_floor" valueReference="48" description="Final learning rate" causality="parameter" variability="fixed" initial="exact" min="0" start="0.005"/>
    <Boolean name="lr_reset_each_trial" valueReference="49" description="Restart the learning-rate schedule at every trial (else once per run)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Enumeration name="trace_cycles" valueReference="50" description="How the eligibility trace is used over the critic cycles of one step" causality="parameter" variability="fixed" initial="exact" declaredType="TraceCycles" start="0"/>
    <Enumeration name="failure_value" valueReference="51" description="The critic's target J(t) at a failure" causality="parameter" variability="fixed" initial="exact" declaredType="FailureValue" start="0"/>
    <Boolean name="gamma_in_critic_gradient" valueReference="52" description="Scale the critic step by gamma (Si &amp; Wang's program)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="critic_renorm" valueReference="53" description="Divide a critic layer by its largest |weight| above this (0: never)" causality="parameter" variability="fixed" initial="exact" min="0" start="1.5"/>
    <Float64 name="actor_renorm" valueReference="54" description="Divide an actor layer by its largest |weight| above this (0: never)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Boolean name="stuck_reinit" valueReference="55" description="Re-initialise all weights when the last failed trials have nearly equal lengths" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="stuck_trials" valueReference="56" description="Failed trials compared by the stuck rule" causality="parameter" variability="fixed" initial="exact" min="2" max="1000" start="3"/>
    <Int32 name="stuck_tolerance" valueReference="57" description="Trial lengths within this many steps count as equal" causality="parameter" variability="fixed" initial="exact" min="0" start="5"/>
    <Int32 name="settle_steps" valueReference="58" description="A trial this long settles the actor: it trains again only after the next failure (0: never)" causality="parameter" variability="fixed" initial="exact" min="0" start="6000"/>
    <Boolean name="learning" valueReference="59" description="Train the networks; false freezes them (evaluation)" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Float64 name="tau_max" valueReference="60" description="Magnitude of the bang-bang torque; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" start="0.5"/>
    <Int32 name="seed" valueReference="61" description="Seed of the initial weights and re-initialisations (ChaCha8, stream 1)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Enumeration name="critic_rule" valueReference="62" description="The critic's error and update rule" causality="parameter" variability="fixed" initial="exact" declaredType="CriticRule" start="0"/>
    <Enumeration name="critic_action" valueReference="63" description="The action the critic sees" causality="parameter" variability="fixed" initial="exact" declaredType="CriticAction" start="0"/>
    <Enumeration name="actor_rule" valueReference="64" description="The actor's update rule" causality="parameter" variability="fixed" initial="exact" declaredType="ActorRule" start="0"/>
    <Float64 name="compare_margin" valueReference="65" description="With actor_rule = compare: the agreement u a* the actor is trained to" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.1"/>
    <Enumeration name="trace_kind" valueReference="66" description="Kind of eligibility trace of the critic (eq. 19-20)" causality="parameter" variability="fixed" initial="exact" declaredType="TraceKind" start="0"/>
    <Float64 name="explore_sigma" valueReference="67" description="Exploration: standard deviation of the correlated noise added to u before the sign (0: none)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Float64 name="explore_rho" valueReference="68" description="Exploration: step-to-step correlation of the noise" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.9"/>
    <Float64 name="explore_decay" valueReference="69" description="Exploration: factor on explore_sigma after every failed trial" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="1"/>
    <Boolean name="forward_view" valueReference="70" description="At each failure, also fit the critic to the recorded trial's lambda-returns (eq. 17-18, offline)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="forward_view_rate" valueReference="71" description="Critic learning rate of the offline forward-view fit" causality="parameter" variability="fixed" initial="exact" min="0" start="0.05"/>
    <Int32 name="forward_view_passes" valueReference="72" description="Passes of the offline forward-view fit over the trial" causality="parameter" variability="fixed" initial="exact" min="1" max="10" start="1"/>
    <Enumeration name="model_action" valueReference="73" description="hdp: how the actor's gradient reaches u through the bang-bang torque" causality="parameter" variability="fixed" initial="exact" declaredType="ModelAction" start="0"/>
    <Enumeration name="model_target" valueReference="74" description="hdp: what the model network predicts" causality="parameter" variability="fixed" initial="exact" declaredType="ModelTarget" start="0"/>
    <Float64 name="lm" valueReference="75" description="hdp: learning rate of the model network" causality="parameter" variability="fixed" initial="exact" min="0" start="0.1"/>
    <Int32 name="Nm" valueReference="76" description="hdp: maximum model training cycles per transition" causality="parameter" variability="fixed" initial="exact" min="0" max="10000" start="10"/>
    <Float64 name="Tm" valueReference="77" description="hdp: model cycles stop when half the squared prediction error is below this" causality="parameter" variability="fixed" initial="exact" min="0" start="0.000001"/>
    <Float64 name="rls_forgetting" valueReference="78" description="model_lqr: forgetting factor of the recursive least squares (1: every transition weighs alike)" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="1"/>
    <Int32 name="lqr_every" valueReference="79" description="model_lqr: steps between gain updates inside a trial (and one after every failure)" causality="parameter" variability="fixed" initial="exact" min="1" start="5"/>
    <Int32 name="lqr_min_transitions" valueReference="80" description="model_lqr: transitions before the first model" causality="parameter" variability="fixed" initial="exact" min="5" start="5"/>
    <Float64 name="lqr_q1" valueReference="81" description="model_lqr: weight of q1 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact" declaredType="1/rad2" min="0" start="1"/>
    <Float64 name="lqr_dq1" valueReference="82" description="model_lqr: weight of dq1 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact" declaredType="s2/rad2" min="0" start="1"/>
    <Float64 name="lqr_q2" valueReference="83" description="model_lqr: weight of q2 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact" declaredType="1/rad2" min="0" start="1"/>
    <Float64 name="lqr_dq2" valueReference="84" description="model_lqr: weight of dq2 in the LQR cost (diagonal of Q)" causality="parameter" variability="fixed" initial="exact" declaredType="s2/rad2" min="0" start="1"/>
    <Float64 name="lqr_r" valueReference="85" description="model_lqr: weight R of the torque in the LQR cost; &gt; 0" causality="parameter" variability="fixed" initial="exact" declaredType="1/(N.m)2" start="1"/>
    <Enumeration name="lqr_explore" valueReference="86" description="model_lqr: the torque before the first model" causality="parameter" variability="fixed" initial="exact" declaredType="LqrExplore" start="1"/>
    <Int32 name="lqr_delay" valueReference="87" description="model_lqr: steps the master delays the torque (0: Gauss-Seidel or dependency order; 1: FMUs stepped side by side, as libcosim and fmpy's simulate_ssp do)" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Enumeration name="actuation" valueReference="88" description="How the action becomes the torque: bang-bang tau_max sign(u) (the paper), or continuous tau_max u within +-tau_max" causality="parameter" variability="fixed" initial="exact" declaredType="Actuation" start="0"/>
    <String name="weights_file" valueReference="89" description="JSON weights file: loaded at initialization when it exists, saved at termination (fmi2Terminate, fmi3Terminate) and on save_weights; empty for none; tunable: set after initialization, it only moves where the next save goes" causality="parameter" variability="tunable" initial="exact">
      <Start value=""/>
    </String>
    <Boolean name="pretrained" valueReference="90" description="Start from the weights packed in this FMU's resources/ for the chosen algorithm (adhdp and model_lqr have them; trained by the project's learners, held-out rates in docs/controller-fmu.md), unless weights_file names an existing file" causality="parameter" variability="fixed" initial="exact" start="false"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies="0 1 2 3 4"/>
    <Output valueReference="7" dependencies="0 1 2 3 4"/>
    <Output valueReference="8" dependencies="0 1 2 3 4"/>
    <Output valueReference="9" dependencies="0 1 2 3 4"/>
    <Output valueReference="10" dependencies="0 1 2 3 4"/>
    <Output valueReference="11" dependencies="0 1 2 3 4"/>
    <Output valueReference="12" dependencies="0 1 2 3 4"/>
    <Output valueReference="13" dependencies="0 1 2 3 4"/>
    <Output valueReference="14" dependencies="0 1 2 3 4"/>
    <Output valueReference="15" dependencies="0 1 2 3 4"/>
    <Output valueReference="16" dependencies="0 1 2 3 4"/>
    <Output valueReference="17" dependencies="0 1 2 3 4"/>
    <Output valueReference="18" dependencies="0 1 2 3 4"/>
    <Output valueReference="19" dependencies="0 1 2 3 4"/>
    <Output valueReference="20" dependencies="0 1 2 3 4"/>
    <Output valueReference="21" dependencies="0 1 2 3 4"/>
    <Output valueReference="22" dependencies="0 1 2 3 4"/>
    <Output valueReference="23" dependencies="0 1 2 3 4"/>
    <Output valueReference="24" dependencies="0 1 2 3 4"/>
    <Output valueReference="25" dependencies="0 1 2 3 4"/>
  </ModelStructure>
</fmiModelDescription>
