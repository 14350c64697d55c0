"""`pendubot-adhdp COMMAND [ARGS]`: the package's commands under one name.

    pendubot-adhdp benchmark ...    Table I through fmpy (docs/benchmark.md)
    pendubot-adhdp learners ...     every learner side by side
    pendubot-adhdp package ...      a controller FMU for your own plant (docs/own-plant.md)
    pendubot-adhdp interface FILE   the interface file as the packager reads it, as JSON

`pendubot-adhdp COMMAND --help` describes each. The commands are also installed under their own
names, `pendubot-adhdp-benchmark`, `pendubot-adhdp-learners` and `pendubot-adhdp-package`, which
run the same code."""

import importlib
import subprocess
import sys

# command -> (module whose main() runs it, or None for the native runner's command of that name; summary)
COMMANDS = {
    "benchmark": ("pendubot_adhdp.benchmark", "Table I through fmpy, checked against the native runner with --native"),
    "learners": ("pendubot_adhdp.learners", "every learner side by side"),
    "package": ("pendubot_adhdp.package", "a controller FMU for your own plant from its interface file"),
    "interface": (None, "an interface file as the packager reads it, checked, as JSON"),
}


def usage():
    width = max(map(len, COMMANDS))
    lines = [f"  {name:<{width}}  {summary}" for name, (_, summary) in COMMANDS.items()]
    return "usage: pendubot-adhdp [--version] COMMAND [ARGS]\n\ncommands:\n" + "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.split("\n\n")[0] + "\n\n" + usage())
        sys.exit(0 if argv else 2)
    if argv[0] == "--version":
        from . import __version__

        print(f"pendubot-adhdp {__version__}")
        return
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        choose = ", ".join(COMMANDS)
        print(f"pendubot-adhdp: unknown command '{name}': choose one of {choose}\n\n{usage()}", file=sys.stderr)
        sys.exit(2)
    module, _ = COMMANDS[name]
    if module is None:
        from .paths import RUNNER

        if not RUNNER.is_file():
            sys.exit(f"pendubot-adhdp {name}: no native runner at {RUNNER}: build the project (scripts/build)")
        sys.exit(subprocess.run([str(RUNNER), name, *rest]).returncode)
    # The commands read their arguments from sys.argv, and name themselves after its first entry.
    sys.argv = [f"pendubot-adhdp {name}", *rest]
    importlib.import_module(module).main()


if __name__ == "__main__":
    main()
