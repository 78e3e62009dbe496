"""`scoria measurements check FILE` and `scoria measurements from-runs RUN_DIR... --out FILE`.

from-runs replaces an existing --out only when it is a file it wrote (its header line), never an
input (a run's file, the --noise-from file).
"""
from ..errors import ScoriaInputError
from ..measurements import (HEADER, OBSERVABLES, from_runs, key_label, load_measurements, observable_key, parse_noise,
                            save_measurements)
from ..options import seed
from ..outputs import check_file, text_starting


def register(sub):
    p = sub.add_parser("measurements", help="check a measurements file, or write one from simulated runs")
    s = p.add_subparsers(dest="action", metavar="ACTION")
    c = s.add_parser("check", help="validate a measurements file and list its observables")
    c.add_argument("file")
    c.set_defaults(func=run_check)
    f = s.add_parser("from-runs", help="measurements from simulated runs (seed scatter as sigma, optional noise)")
    f.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    f.add_argument("--out", required=True, help="measurements YAML to write (an existing file only if "
                                                "an earlier from-runs wrote it)")
    f.add_argument("--noise-from", metavar="FILE_OR_FRACTION",
                   help="add Gaussian noise: a fraction of each value, or the sigmas of a measurements file")
    f.add_argument("--seed", type=seed, default=0, help="seed (>= 0) of the added noise (default 0)")
    f.add_argument("--observables", help="comma-separated names to keep (default: all the runs produce)")
    f.set_defaults(func=run_from_runs)
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])


def run_check(args):
    obs = load_measurements(args.file)
    for o in obs:
        units = "" if o["units"] == "1" else " " + o["units"]
        what = (f"{o['value']:g} ± {o['sigma']:g}{units}" if "value" in o
                else f"curve of {len(o['x'])} points ({o['x_units']} -> {o['units']})")
        source = " ".join(str(o["source"]).split())
        print(f"{key_label(observable_key(o)):<44} {what:<30} {o['kind']}: "
              f"{source[:70] + ('…' if len(source) > 70 else '')}")
    print(f"{args.file}: {len(obs)} observables, valid")
    return 0


def run_from_runs(args):
    inputs = list(args.run_dirs) + ([args.noise_from] if args.noise_from else [])
    check_file(args.out, inputs, owned=text_starting(HEADER), what="measurements file")   # before any work
    names = [n.strip() for n in args.observables.split(",") if n.strip()] if args.observables else None
    unknown = [n for n in names or [] if n not in OBSERVABLES]
    if unknown:
        raise ScoriaInputError(f"--observables: {unknown[0]!r} is not an observable; known: {', '.join(OBSERVABLES)}")
    noise = parse_noise(args.noise_from) if args.noise_from else None
    notes = []
    obs = from_runs(args.run_dirs, noise=noise, seed=args.seed, names=names, notes=notes)
    save_measurements(args.out, obs, description=f"synthetic measurements from {len(args.run_dirs)} run(s)")
    for o in obs:
        what = (f"{o['value']:.4g} ± {o['sigma']:.2g} {o['units']}" if "value" in o
                else f"curve of {len(o['x'])} points")
        print(f"{key_label(observable_key(o)):<44} {what}")
    for n in notes:
        print(f"note: {n}")
    print(f"wrote {args.out} ({len(obs)} observables)")
    return 0
