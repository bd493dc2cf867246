"""`gelparticles scenes`: the shipped scenes. Its parser (``add_parser``) and its handler."""
from __future__ import annotations


from .. import jsonout
from ..shipped import scene_dir, shipped


def cmd_scenes(args) -> int:
    rows = shipped()
    if args.json:
        print(jsonout.dumps({"scenes": rows}))
        return 0
    for r in rows:
        print(f"{r['name']:24s} {r['description']}")
    print(f"({scene_dir()}; `gelparticles run NAME` takes any unique start of a name)")
    return 0


def add_parser(sub):
    sc = sub.add_parser("scenes", help="list the shipped scenes (name, file, description)")
    sc.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    sc.set_defaults(func=cmd_scenes)
