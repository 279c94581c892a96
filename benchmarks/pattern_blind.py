"""The lifted translator on other people's words: the blind pattern-catalogue set (issue 22).

``benchmarks/data/harbour_blind.jsonl`` was written by a helper who had not seen the synthesis
code, from the catalogue's definitions alone (nl2ltl_ros/lifted/catalogue.py), over our own
harbour domain (``config/domains/harbour.yaml``); no model is trained on it.  Each command is
translated with ``--domain harbour`` and the defaults, and scored:

* **right**: status ok and the formula Spot-equivalent to the gold one (unsupported commands:
  any status but ok);
* **clarify**: status clarify or error on a supported command (the user is asked);
* **ok but wrong**: status ok with a formula that means something else (unsupported: ok at all).

Also the top answer's semantic accuracy whatever its status.  Per family in a table.

    .venv/bin/python benchmarks/pattern_blind.py --model MODEL_DIR [--data FILE] [--domain harbour]

Writes ``benchmarks/results/patterns/blind.{json,md,png}`` and the per-command records.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections import Counter, defaultdict
from pathlib import Path

from tqdm import tqdm

from nl2ltl_ros.ltl.spot_bridge import equivalent, parse_spot
from nl2ltl_ros.translation import TranslatorConfig
from nl2ltl_ros.translation.lifted_model import LiftedTranslator

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "benchmarks" / "data" / "harbour_blind.jsonl"
OUT = REPO / "benchmarks" / "results" / "patterns"


def score_rows(rows: list[dict], results) -> list[dict]:
    records = []
    for row, r in zip(rows, results):
        gold = parse_spot(row["ltl"]) if row.get("ltl") else None
        same = bool(gold is not None and r.formula is not None and equivalent(gold, r.formula))
        ok = r.status.value == "ok"
        if gold is None:
            outcome = "right" if not ok else "ok_wrong"
        else:
            outcome = "right" if ok and same else ("ok_wrong" if ok else "clarify")
        records.append({"id": row.get("id"), "family": row["family"], "places": row.get("places"),
                        "command": row["command"], "gold": row.get("ltl"), "answer": r.ltl,
                        "status": r.status.value, "confidence": round(float(r.confidence or 0), 4),
                        "semantic": same, "outcome": outcome, "error": r.error})
    return records


def table(records: list[dict]) -> tuple[list[dict], dict]:
    by = defaultdict(list)
    for rec in records:
        by[rec["family"]].append(rec)

    def line(name, recs):
        c = Counter(r["outcome"] for r in recs)
        n = len(recs)
        sem = sum(r["semantic"] for r in recs if r["gold"]) / max(1, sum(1 for r in recs if r["gold"]))
        return {"family": name, "n": n, "right": 100 * c["right"] / n, "clarify": 100 * c["clarify"] / n,
                "ok_wrong": 100 * c["ok_wrong"] / n, "semantic_top": 100 * sem}

    rows = [line(f, by[f]) for f in sorted(by, key=lambda f: (f == "unsupported", f))]
    return rows, line("all", records)


def halves(records: list[dict]) -> dict:
    """Totals over the odd ids (the half whose errors were looked at while writing the meaning
    check's rules) and the even ids (never looked at): the even half is the honest figure."""
    odd = [r for r in records if int(r["id"].split("-")[1]) % 2 == 1]
    even = [r for r in records if int(r["id"].split("-")[1]) % 2 == 0]
    return {"odd ids (errors analysed)": table(odd)[1], "even ids (untouched)": table(even)[1]}


def write(rows, total, meta, records, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    split = halves(records)
    (out / "blind.json").write_text(json.dumps({"meta": meta, "total": total, "halves": split, "families": rows},
                                               indent=2) + "\n")
    with open(out / "blind_records.jsonl", "w", encoding="utf-8") as fh:
        for r in records:
            fh.write(json.dumps(r, ensure_ascii=False) + "\n")
    lines = [f"# Blind pattern set ({meta['data']}), domain {meta['domain']}", "",
             f"model `{meta['model']}`; {meta['commands']} commands; {meta['seconds']:.0f} s; "
             f"load average {meta['load_before']} before, {meta['load_after']} after", "",
             "| family | n | right % | clarify % | ok but wrong % | top answer semantic % |",
             "|---|---|---|---|---|---|"]
    for r in [*rows, total]:
        name = f"**{r['family']}**" if r["family"] == "all" else r["family"]
        lines.append(f"| {name} | {r['n']} | {r['right']:.1f} | {r['clarify']:.1f} | {r['ok_wrong']:.1f} | "
                     f"{r['semantic_top']:.1f} |")
    lines += ["", "| half | n | right % | clarify % | ok but wrong % | top answer semantic % |", "|---|---|---|---|---|---|"]
    for name, r in split.items():
        lines.append(f"| {name} | {r['n']} | {r['right']:.1f} | {r['clarify']:.1f} | {r['ok_wrong']:.1f} | "
                     f"{r['semantic_top']:.1f} |")
    (out / "blind.md").write_text("\n".join(lines) + "\n")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(10, 6))
        names = [r["family"] for r in rows]
        left = [0.0] * len(rows)
        for key, colour in (("right", "tab:green"), ("clarify", "tab:orange"), ("ok_wrong", "tab:red")):
            vals = [r[key] for r in rows]
            ax.barh(names, vals, left=left, color=colour, label=key.replace("_", " "))
            left = [a + b for a, b in zip(left, vals)]
        ax.invert_yaxis()
        ax.set_xlabel("% of commands")
        ax.set_title(f"blind pattern set: right {total['right']:.1f}%, ok-but-wrong {total['ok_wrong']:.1f}%")
        ax.legend(loc="lower right")
        fig.tight_layout()
        fig.savefig(out / "blind.png", dpi=110)
    except ImportError:  # matplotlib is in the [bench] extra
        pass


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", required=True, type=Path, help="a lifted model (train --lifted)")
    ap.add_argument("--data", type=Path, default=DATA)
    ap.add_argument("--domain", default="harbour")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--meaning-check", action=argparse.BooleanOptionalAction, default=True,
                    help="TranslatorConfig.meaning_check (on by default); off shows what the check catches")
    args = ap.parse_args()
    rows = [json.loads(x) for x in args.data.read_text(encoding="utf-8").splitlines() if x.strip()]
    load_before = round(os.getloadavg()[0], 2)
    cfg = TranslatorConfig(meaning_check=args.meaning_check, **({"num_threads": args.threads} if args.threads else {}))
    tr = LiftedTranslator.load(args.model, cfg, args.domain)
    start = time.monotonic()
    results = []
    for i in tqdm(range(0, len(rows), 32), desc="translate", unit="batch"):
        results.extend(tr.translate_batch([r["command"] for r in rows[i:i + 32]]))
    seconds = time.monotonic() - start
    records = score_rows(rows, results)
    fams, total = table(records)
    meta = {"model": str(args.model), "data": str(args.data.relative_to(REPO) if args.data.is_relative_to(REPO) else args.data),
            "domain": args.domain, "meaning_check": args.meaning_check, "commands": len(rows), "seconds": seconds, "load_before": load_before,
            "load_after": round(os.getloadavg()[0], 2)}
    write(fams, total, meta, records, args.out)
    print((args.out / "blind.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
