"""Entry points in forked children of one preloaded server: a subprocess without the import cost.

``python train.py ...`` spends 2-5 s of a 2-core machine importing torch, Hydra, pysc2 and sc2hrl
before it does anything, and the suite runs such commands about 150 times. :func:`run_script`
forks each command instead from a server that imported those modules once (multiprocessing's
``forkserver``: the server only imports, it never runs a torch op, so each child starts its thread
pools fresh). A child is still a process of its own, with the command's argv, cwd, environment,
exit code, stdout and stderr, as ``subprocess.run`` gives them. The tests that signal or kill their
process (Ctrl-C, kill -9) keep real subprocesses, and ``SC2HRL_TEST_SUBPROCESS=1`` makes every
command one (what CI's first README command and those tests still check: a fresh interpreter).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import runpy
import subprocess
import sys
import tempfile
import traceback
from pathlib import Path

# torch._dynamo (2-3 s) is imported lazily by torch.optim's first optimiser, matplotlib (about 1 s) by
# the first plot: both by nearly every command, so the server imports them once too. Neither import
# starts a thread nor runs a torch op (the server's thread count stays as it was).
PRELOAD = ["torch", "hydra", "pysc2.lib.actions", "tensorboard", "sc2hrl.wiring.agents", "sc2hrl.wiring.envs",
           "sc2hrl.loops.train", "sc2hrl.loops.evaluation", "sc2hrl.loops.distill", "sc2hrl.envs.batched",
           "sc2hrl.config.schemas", "torch.utils.tensorboard", "torch._dynamo", "matplotlib.backends.backend_agg",
           "matplotlib.pyplot"]
_context = None


def _server():
    global _context
    if _context is None:
        _context = mp.get_context("forkserver")
        _context.set_forkserver_preload(PRELOAD)
    return _context


def minigame_configs() -> None:
    """The prelude of ``tests/minigame/conftest.py``'s runs: the minigame schemas in Hydra's store."""
    from hydra.core.config_store import ConfigStore

    from sc2hrl.envs.minigame_schema import register_minigame_configs

    register_minigame_configs(ConfigStore.instance())


PRELUDES = {"minigame_configs": minigame_configs}


def _child(argv: list[str], cwd: str, env: dict, out: str, err: str, prelude: str | None) -> None:
    """In the forked child: the command's process state, then the script as ``__main__``."""
    os.chdir(cwd)
    os.environ.clear()
    os.environ.update(env)
    for fd, path in ((1, out), (2, err)):
        f = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(f, fd)
        os.close(f)
    sys.argv = list(argv)
    sys.path.insert(0, str(Path(argv[0]).resolve().parent))  # what `python script.py` puts first
    try:
        if prelude:
            PRELUDES[prelude]()
        runpy.run_path(argv[0], run_name="__main__")
    except SystemExit:
        raise  # multiprocessing turns its code into the exit code, as the interpreter does
    except BaseException:
        traceback.print_exc()
        sys.stderr.flush()
        raise SystemExit(1) from None
    finally:
        sys.stdout.flush()
        sys.stderr.flush()


def run_script(argv: list[str], cwd: Path, env: dict, timeout: float,
               prelude: str | None = None) -> subprocess.CompletedProcess:
    """``subprocess.run([python, *argv], cwd=cwd, env=env, capture_output=True, text=True,
    timeout=timeout)``, forked from the preloaded server unless SC2HRL_TEST_SUBPROCESS=1."""
    if os.environ.get("SC2HRL_TEST_SUBPROCESS") == "1":
        if prelude:
            shim = (f"import sys, runpy, tests.forked as f; f.PRELUDES[{prelude!r}](); sys.argv = sys.argv[1:]; "
                    "runpy.run_path(sys.argv[0], run_name='__main__')")
            cmd = [sys.executable, "-c", shim, *argv]
        else:
            cmd = [sys.executable, *argv]
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    with tempfile.TemporaryDirectory(prefix="sc2hrl-fork-") as tmp:
        out, err = os.path.join(tmp, "stdout"), os.path.join(tmp, "stderr")
        child = _server().Process(target=_child, args=(list(argv), str(cwd), dict(env), out, err, prelude))
        child.start()
        child.join(timeout)
        if child.exitcode is None:
            child.kill()
            child.join()
            raise subprocess.TimeoutExpired(argv, timeout)
        return subprocess.CompletedProcess(argv, child.exitcode, Path(out).read_text(), Path(err).read_text())
