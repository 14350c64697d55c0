"""The Gymnasium ids of the package, registered by entry point when `pendubot_adhdp` is imported."""

from . import paths

# The plant FMUs with Discrete(2) actions, the bang-bang torque (pendubot_adhdp.envs.PlantEnv).
PLANT_ENV_IDS = {
    "pendubot_adhdp/Pendubot-v0": "pendubot",
    "pendubot_adhdp/PendubotLab-v0": "pendubot_lab",
    "pendubot_adhdp/CartPole-v0": "cartpole",
}
# The shipped plants by their interface files, with continuous actions
# (pendubot_adhdp.interface_env.InterfaceEnv).
INTERFACE_ENV_IDS = {
    "pendubot_adhdp/PendubotContinuous-v0": ("pendubot.toml", "Pendubot.fmu"),
    "pendubot_adhdp/CartPoleContinuous-v0": ("cartpole.toml", "CartPole.fmu"),
}


def register(gym):
    """Registers every id with `gym` (the gymnasium module); idempotent."""
    for env_id, plant in PLANT_ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="pendubot_adhdp.envs:PlantEnv", kwargs={"plant": plant})
    for env_id, (interface, fmu) in INTERFACE_ENV_IDS.items():
        if env_id not in gym.registry:
            kwargs = {
                "interface": paths.INTERFACES / interface,
                "fmu_path": paths.DIST / fmu,
                "actuation": "continuous",
            }
            gym.register(id=env_id, entry_point="pendubot_adhdp.interface_env:InterfaceEnv", kwargs=kwargs)
