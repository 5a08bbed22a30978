#!/usr/bin/env python3
"""What the tools share: the quadgait binary, a sweep run, a table read with its sidecar.

The scripts beside this one import it (`import qg`). The binary is, the first one given:
`--quadgait BIN`, the environment variable QUADGAIT_BIN, this checkout's release build
(`cargo build --release`), `quadgait` on PATH, this checkout's debug build; where none exists the script stops with one `error:` line,
exit 2. Run alone, this prints that binary, for shell scripts:

    python3 tools/qg.py [--quadgait BIN]

- `binary(given)`: the binary's path (or one `error:` line and exit 2).
- `sweep(binary, out, thetas=..., duration_s=..., sets=..., ...)`: runs `quadgait sweep` from
  keyword arguments into the folder `out`; `sweep_command` is its command line. A failed
  command raises `Failed` (its exit code and quadgait's `error:` line).
- `read_table(path)`: a table's rows (dicts of strings, as `csv.DictReader` gives them) with its
  sidecar `FILE.meta.toml` (`settings`, `origin`, the whole document as `meta`); `read_sidecar`
  reads a sidecar alone, e.g. a run CSV's `[[recovery]]` tables. Unreadable input raises
  `InputError`.
- `add_search_args`, `import_optuna`: the flags and set-up every search driver shares.
- `fail(message, code)`: one `error:` line on stderr and exit `code` (2: the input was wrong,
  1: the run failed), the convention of quadgait itself.
"""

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
ENV_BINARY = "QUADGAIT_BIN"
BINARY_HELP = (f"the quadgait binary (default: ${ENV_BINARY}, else this checkout's release build, "
               "else quadgait on PATH, else the debug build)")


class InputError(Exception):
    """A file read as input is missing, unreadable or malformed (exit 2)."""


class Failed(Exception):
    """A quadgait command failed: `returncode` and `why`, quadgait's `error:` line."""

    def __init__(self, cmd, returncode, stderr):
        self.cmd, self.returncode = cmd, returncode
        self.why = last_error_line(stderr) or f"exit {returncode}"
        super().__init__(f"quadgait {cmd[1] if len(cmd) > 1 else ''} failed (exit {returncode}): {self.why}")

    @property
    def input_refused(self):
        """quadgait refused its input (exit 2): a flag, a config value, a robot out of reach."""
        return self.returncode == 2


def fail(message, code=2):
    """One `error:` line on stderr, then exit `code` (2 input, 1 run failed)."""
    text = " ".join(str(message).split())
    print(f"error: {text.removeprefix('error: ')}", file=sys.stderr)
    sys.exit(code)


def last_error_line(text):
    """quadgait's `error:` line in `text` without the prefix, else its last non-empty line."""
    lines = [l.strip() for l in (text or "").splitlines() if l.strip()]
    errors = [l for l in lines if l.startswith("error:")]
    line = errors[-1] if errors else (lines[-1] if lines else "")
    return line.removeprefix("error:").strip()


def default_binary():
    """Where quadgait is when none is named: this checkout's release build, else `quadgait` on
    PATH (an installed one, `cargo install --path .`), else this checkout's debug build; the
    release build's path (for the error) when none exists."""
    release = os.path.join(ROOT, "target", "release", "quadgait")
    for candidate in (release, shutil.which("quadgait"),
                      os.path.join(ROOT, "target", "debug", "quadgait")):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    return release


def add_binary_arg(ap):
    """The `--quadgait BIN` flag every script takes."""
    ap.add_argument("--quadgait", metavar="BIN", default=None, help=BINARY_HELP)


def binary(given=None):
    """The quadgait binary: `given` (--quadgait), else $QUADGAIT_BIN, else this checkout's
    release build; a bare name is looked up on PATH. One `error:` line and exit 2 where it does
    not exist."""
    env = os.environ.get(ENV_BINARY) or None
    path, source = (given, "--quadgait") if given else (env, ENV_BINARY) if env else (default_binary(), None)
    if os.sep not in path and not os.path.exists(path):
        path = shutil.which(path) or path
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        named = f" (from {source})" if source else ""
        tried = "" if source else " (nor quadgait on PATH, nor a debug build)"
        fail(f"no quadgait binary at {path}{named}{tried}: build it with `cargo build --release`, "
             f"or name one with --quadgait BIN or {ENV_BINARY}=BIN", 2)
    return path


def run(qg, args, capture=True):
    """Runs `qg args...`; its CompletedProcess (text), or raises `Failed`."""
    cmd = [qg, *map(str, args)]
    done = subprocess.run(cmd, capture_output=capture, text=True)
    if done.returncode != 0:
        raise Failed(cmd, done.returncode, done.stderr if capture else "")
    return done


def numbers(flag, text):
    """A flag's comma-separated numbers (`--low 0.4,0.6`), or one `error:` line and exit 2."""
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        fail(f"{flag} {text}: not comma-separated numbers", 2)


def theta_range(thetas):
    """`--from-deg`, `--to-deg`, `--step-deg` covering `thetas` (evenly spaced, degrees)."""
    lo, hi = min(thetas), max(thetas)
    step = (hi - lo) / (len(thetas) - 1) if len(thetas) > 1 and hi > lo else 1.0
    return lo, hi, step


def set_args(sets):
    """`--set KEY=VALUE` flags from a dict or from `KEY=VALUE` strings."""
    pairs = sets.items() if isinstance(sets, dict) else (s.split("=", 1) for s in sets)
    return [x for k, v in pairs for x in ("--set", f"{k}={v}")]


def sweep_command(qg, out, *, thetas=None, from_deg=None, to_deg=None, step_deg=None,
                  duration_s=None, ensemble=None, jobs=None, robot=None, sigma=None, t1_ms=None,
                  params=(), sets=(), quiet=True, extra=()):
    """The `quadgait sweep` command line: θ' as `thetas` (a list) or `from_deg`/`to_deg`/
    `step_deg`; `params` are `--param KEY=FROM:TO:STEP` axes, `sets` config changes (a dict or
    `KEY=VALUE` strings), `extra` any further flags. None leaves a flag to quadgait's default."""
    if thetas is not None:
        from_deg, to_deg, step_deg = theta_range(thetas)
    cmd = [qg, "sweep"]
    for flag, value in [("--robot", robot), ("--from-deg", from_deg), ("--to-deg", to_deg),
                        ("--step-deg", None if step_deg is None else f"{step_deg:.6g}"),
                        ("--duration-s", duration_s), ("--sigma", sigma), ("--t1-ms", t1_ms),
                        ("--ensemble", ensemble), ("--jobs", jobs or None)]:
        if value is not None:
            cmd += [flag, str(value)]
    for p in params:
        cmd += ["--param", p]
    cmd += set_args(sets)
    if quiet:
        cmd.append("--quiet")
    return cmd + [*map(str, extra), "--out", str(out)]


def sweep(qg, out, **kw):
    """Runs `quadgait sweep` (see `sweep_command`) into the folder `out`; returns `out`.
    Raises `Failed` where quadgait fails (`input_refused`: it refused the conditions)."""
    cmd = sweep_command(qg, out, **kw)
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise Failed(cmd, done.returncode, done.stderr)
    return out


class Table:
    """A table's rows (dicts of strings) and its sidecar: `settings`, `origin` and the whole
    document `meta` (None, and `{}`s, where the table has no sidecar)."""

    def __init__(self, path, rows, meta):
        self.path, self.rows, self.meta = path, rows, meta
        self.settings = (meta or {}).get("settings", {})
        self.origin = (meta or {}).get("origin", {})


def sidecar_of(table):
    """The sidecar quadgait writes beside a table or run CSV: `FILE.meta.toml`."""
    return f"{table}.meta.toml"


def read_sidecar(table, required=True):
    """The sidecar of `table` as a dict (tomllib); None where there is none and not `required`."""
    path = sidecar_of(table)
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        if required:
            raise InputError(f"{table} has no sidecar {os.path.basename(path)}: not a table quadgait wrote")
        return None
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise InputError(f"cannot read {path}: {e}")


def read_table(path, sidecar=True):
    """A sweep table (or any quadgait CSV) with its sidecar; `sidecar=False` accepts a table
    without one (its settings are then `{}`)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"cannot read {path}: {e}")
    return Table(path, rows, read_sidecar(path, required=sidecar))


def add_search_args(ap, work):
    """The flags of every search driver: its work folder, the binary, threads, the sampler's seed."""
    ap.add_argument("--work", default=work, help="where the trials' sweeps run")
    ap.add_argument("--keep", action="store_true", help="keep each trial's sweep folders")
    add_binary_arg(ap)
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--seed", type=int, default=1)


def import_optuna():
    """Optuna, quietened; one `error:` line and exit 2 where it is missing."""
    try:
        import optuna
    except ImportError:
        fail("this search needs Optuna: pip install optuna", 2)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_binary_arg(ap)
    print(binary(ap.parse_args().quadgait))


if __name__ == "__main__":
    main()
