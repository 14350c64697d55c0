"""pendubot-adhdp from Python: the built FMUs and SSPs (`fmu`, `ssp`), fmpy masters that couple a
plant FMU and a controller FMU (`pendubot_adhdp.cosim`, `pendubot_adhdp.loop`), the plants as
Gymnasium environments (registered when the package is imported, if Gymnasium is installed),
parameters, LQR designs, statistics and reports."""

from . import paths

__version__ = paths.version()

# The names of the built FMUs and SSPs, as the build wrote them (scripts/build, or the wheel).
FMUS = paths.built(".fmu")
SSPS = paths.built(".ssp")


def fmu(name, fmi=2):
    """The path of the built FMU `name` (one of `FMUS`) for FMI 2.0 (`fmi=2`) or FMI 3.0 (`fmi=3`)."""
    if fmi not in (2, 3):
        raise ValueError(f"fmi = {fmi!r}: the FMUs are built for FMI 2 and 3")
    return _built("FMU", name, FMUS, paths.fmu_file(name, fmi))


def ssp(name="PendubotADHDP"):
    """The path of the built SSP `name` (one of `SSPS`): a plant and a controller coupled at 10 ms."""
    return _built("SSP", name, SSPS, paths.DIST / f"{name}.ssp")


def _built(kind, name, names, path):
    """`path`, where the build wrote `name`; a ValueError for a name it does not write."""
    if not names:
        raise FileNotFoundError(f"no {kind} is built in {paths.DIST}: run scripts/build in the checkout")
    if name not in names:
        raise ValueError(f"no {kind} named {name!r}: the {kind}s are {', '.join(names)}")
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
