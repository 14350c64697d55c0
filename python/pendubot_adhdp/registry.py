"""The Gymnasium ids of the package, registered by entry point when `pendubot_adhdp` is imported:
each is pendubot_adhdp.envs.PlantEnv with the keywords here."""

# The shipped plants with the bang-bang actions of their interface files, Discrete(2), and with
# continuous ones, Box(-1, 1).
ENV_IDS = {
    "pendubot_adhdp/Pendubot-v0": {"plant": "pendubot"},
    "pendubot_adhdp/PendubotLab-v0": {"plant": "pendubot_lab"},
    "pendubot_adhdp/CartPole-v0": {"plant": "cartpole"},
    "pendubot_adhdp/PendubotContinuous-v0": {"plant": "pendubot", "actuation": "continuous"},
    "pendubot_adhdp/CartPoleContinuous-v0": {"plant": "cartpole", "actuation": "continuous"},
}


def register(gym):
    """Registers every id with `gym` (the gymnasium module); idempotent."""
    for env_id, kwargs in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="pendubot_adhdp.envs:PlantEnv", kwargs=dict(kwargs))
