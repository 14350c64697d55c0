"""pendubot-adhdp from Python: the built FMUs and SSPs (`fmu`, `ssp`), fmpy masters that couple a
plant FMU and a controller FMU (`pendubot_adhdp.cosim`, `pendubot_adhdp.loop`), the plants as
Gymnasium environments (registered when the package is imported, if Gymnasium is installed),
parameters, LQR designs, statistics and reports."""

from . import paths

__version__ = paths.version()

FMUS = ("Pendubot", "CartPole", "ADHDPController", "PendubotController", "CartPoleController")
SSPS = ("PendubotADHDP", "PendubotPackaged", "CartPolePackaged")


def fmu(name, fmi=2):
    """The path of the built FMU `name` (one of `FMUS`) for FMI 2.0 (`fmi=2`) or FMI 3.0 (`fmi=3`)."""
    if name not in FMUS:
        raise ValueError(f"no FMU named {name!r}: the FMUs are {', '.join(FMUS)}")
    if fmi not in (2, 3):
        raise ValueError(f"fmi = {fmi!r}: the FMUs are built for FMI 2 and 3")
    path = paths.DIST / (f"{name}.fmu" if fmi == 2 else f"{name}-fmi3.fmu")
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: run scripts/build in the checkout")
    return path


def ssp(name="PendubotADHDP"):
    """The path of the built SSP `name` (one of `SSPS`): a plant and a controller coupled at 10 ms."""
    if name not in SSPS:
        raise ValueError(f"no SSP named {name!r}: the SSPs are {', '.join(SSPS)}")
    path = paths.DIST / f"{name}.ssp"
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: run scripts/build in the checkout")
    return path


def interface(name):
    """The path of a shipped plant interface file (`pendubot` or `cartpole`), the input of the
    packager (`pendubot-adhdp-package`) and of `InterfaceEnv`."""
    path = paths.INTERFACES / f"{name}.toml"
    if not path.is_file():
        raise FileNotFoundError(f"no interface file {path}")
    return path


def _register_environments():
    """Registers the Gymnasium ids (`pendubot_adhdp/Pendubot-v0`, ...) by entry point, so that the
    environments' modules load only when an id is made."""
    try:
        import gymnasium
    except ImportError:
        return
    from .registry import register

    register(gymnasium)


_register_environments()
