"""The unpacked FMUs of `pendubot_adhdp.handle.Fmu`: each is removed once its `Fmu` is done with,
by the process that unpacked it and by no other."""

import copy as copy_module
import gc
import multiprocessing
import os
import pickle
import subprocess
import sys

from conftest import fmu_file
from pendubot_adhdp.handle import Fmu


def test_close_and_a_with_block_remove_the_unpacked_fmu():
    fmu = Fmu(fmu_file("Pendubot"))
    assert os.path.isfile(os.path.join(fmu.dir, "modelDescription.xml"))
    fmu.close()
    assert not os.path.exists(fmu.dir)
    fmu.close()  # a second close does nothing

    with Fmu(fmu_file("Pendubot")) as fmu:
        instance = fmu.instance()
        instance.close()
        assert os.path.isdir(fmu.dir)
    assert not os.path.exists(fmu.dir)


def test_an_fmu_left_open_is_removed_when_collected_and_at_exit():
    fmu = Fmu(fmu_file("Pendubot"))
    directory = fmu.dir
    del fmu
    gc.collect()
    assert not os.path.exists(directory)

    script = f"from pendubot_adhdp.handle import Fmu\nprint(Fmu({fmu_file('Pendubot')!r}).dir)\n"
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert os.path.isabs(run.stdout.strip())
    assert not os.path.exists(run.stdout.strip())


def _leave(fmu):
    # The child drops its copy and exits as a script does, running its exit handlers.
    del fmu
    gc.collect()
    sys.exit(0)


def test_other_processes_leave_the_masters_fmu_alone():
    with Fmu(fmu_file("Pendubot")) as fmu:
        for method in ("fork", "spawn"):
            child = multiprocessing.get_context(method).Process(target=_leave, args=(fmu,))
            child.start()
            child.join()
            assert child.exitcode == 0, method
            assert os.path.isfile(os.path.join(fmu.dir, "modelDescription.xml")), method
        for copy in (pickle.loads(pickle.dumps(fmu)), copy_module.deepcopy(fmu)):
            copy.close()
            del copy
            gc.collect()
            assert os.path.isdir(fmu.dir)
    assert not os.path.exists(fmu.dir)
