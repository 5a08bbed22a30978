"""What the tools share: where the quadgait binary is, and the flags and set-up every search takes."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def default_binary():
    """The release binary of this checkout."""
    return os.path.join(HERE, "..", "target", "release", "quadgait")


def add_search_args(ap, work):
    """The flags of every search driver: its work folder, the binary, threads, the sampler's seed."""
    ap.add_argument("--work", default=work, help="where the trials' sweeps run")
    ap.add_argument("--keep", action="store_true", help="keep each trial's sweep folders")
    ap.add_argument("--quadgait", default=None, help="the quadgait binary (default: this checkout's release build)")
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--seed", type=int, default=1)


def import_optuna(args):
    """Optuna, quietened, with `args.quadgait` resolved; one clear line where it is missing."""
    try:
        import optuna
    except ImportError:
        sys.exit("error: this search needs Optuna: pip install optuna")
    if args.quadgait is None:
        args.quadgait = default_binary()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna
