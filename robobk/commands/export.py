"""``robobk export NET OUT``: convert a net between YAML, PNML and Graphviz DOT."""

from __future__ import annotations


def register(sub):
    p = sub.add_parser("export", help="convert a net: .yaml, .pnml or .dot (by OUT's suffix)",
                       description=__doc__)
    p.add_argument("net", help="input net (.yaml or .pnml)")
    p.add_argument("out", help="output file; its suffix chooses the format (.yaml, .pnml, .dot)")
    p.set_defaults(func=run)


def run(args) -> int:
    from petri.io import load_net, save_net

    net = load_net(args.net)
    save_net(net, args.out)
    print(f"wrote {args.out}")
    return 0
