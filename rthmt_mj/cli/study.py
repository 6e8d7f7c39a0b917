"""``rthmt study list | run NAME... | run --all [--fast] | check | render [--check]``: the
registered studies (studies/registry.py), their results (results/NAME/result.json) and the
Markdown blocks rendered from them (rthmt_mj/study)."""
from __future__ import annotations

from ..errors import EXIT_STUDY_STALE, RthmtError


def _root():
    from ..study.registry import checkout_root

    return checkout_root()


def _cmd_study(args) -> int:
    from ..study import find, load_result, registered, render_all, run_study, stale_reasons

    root = _root()
    studies = registered()
    if args.study_cmd == "list":
        for s in studies:
            result = load_result(s.name, root)
            made = f"{result['run_time_s']} s" if result else "no result"
            print(f"{s.name:28s} {'fast' if s.fast else 'slow'}  {made:>10s}  {s.description}")
        return 0
    if args.study_cmd == "run":
        if args.all == bool(args.names):
            raise RthmtError("rthmt study run: name studies or give --all", "<command line>")
        chosen = [s for s in studies if s.fast or not args.fast] if args.all else \
            [find(n) for n in args.names]
        # a study that reads another's result runs after it
        order = sorted(chosen, key=lambda s: len(s.uses))
        for s in order:
            print(f"{s.name}: running", flush=True)
            result = run_study(s, root)
            print(f"{s.name}: {result['run_time_s']} s -> results/{s.name}/result.json",
                  flush=True)
        if not args.no_render:
            for kind, message in render_all(root, lambda n: load_result(n, root)):
                print(("rendered " if kind == "differs" else "") + message)
        return 0
    if args.study_cmd == "render":
        problems = render_all(root, lambda n: load_result(n, root), check=args.check)
        for kind, message in problems:
            print(message if args.check or kind == "missing" else "rendered " + message)
        bad = [p for p in problems if p[0] == "missing" or args.check]
        return EXIT_STUDY_STALE if bad else 0
    if args.study_cmd == "check":
        stale = 0
        for s in studies:
            reasons = stale_reasons(s, load_result(s.name, root), root,
                                    lambda n: load_result(n, root))
            if reasons:
                stale += 1
                print(f"{s.name}: stale: {'; '.join(reasons)}")
        problems = render_all(root, lambda n: load_result(n, root), check=True)
        for _, message in problems:
            print(message)
        if stale or problems:
            print(f"{stale} stale result(s), {len(problems)} block(s) to render: "
                  "rthmt study run NAME, then rthmt study render")
            return EXIT_STUDY_STALE
        print(f"{len(studies)} studies: every result matches its code and inputs, every "
              "block its result")
        return 0
    raise RthmtError(f"unknown study command {args.study_cmd}")


def register(sub) -> None:
    study = sub.add_parser("study", help="the studies behind every number of the docs: list, "
                           "run, check, render")
    ssub = study.add_subparsers(dest="study_cmd", required=True)
    ssub.add_parser("list", help="the registered studies, fast or slow, their last run time")
    run = ssub.add_parser("run", help="run studies, write results/NAME/, render the docs")
    run.add_argument("names", nargs="*", help="study names")
    run.add_argument("--all", action="store_true", help="every registered study")
    run.add_argument("--fast", action="store_true", help="with --all: the fast ones only")
    run.add_argument("--no-render", action="store_true", help="do not render the docs after")
    ssub.add_parser("check", help="which results are older than their code or inputs, which "
                    "blocks differ from their results (exit 9)")
    render = ssub.add_parser("render", help="write the marked blocks of README.md and docs/ "
                             "from the results")
    render.add_argument("--check", action="store_true",
                        help="only say which blocks differ (exit 9)")
    study.set_defaults(func=_cmd_study)
