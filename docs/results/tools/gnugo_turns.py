#!/usr/bin/env python3
"""Where rzero's games against GNU Go were lost, as GNU Go judges them.

Usage: python3 docs/results/tools/gnugo_turns.py MATCH.jsonl

MATCH.jsonl is an `arena` record of Go games between an `az:` player and GNU Go (at
/usr/games/gnugo). For each game it prints, as a Markdown table row: rzero's colour, the last ply
after which GNU Go's `estimate_score` still favoured rzero (the game's turning point), the plies
played before the first two passes (where the cleanup began), GNU Go's first pass, GNU Go's
`final_score` at those passes, and the rules' final count.
"""
import json
import subprocess
import sys

GNUGO = ["/usr/games/gnugo", "--mode", "gtp", "--chinese-rules", "--positional-superko"]


def answers(commands):
    """GNU Go's non-empty answers to `commands`, in order."""
    out = subprocess.run(GNUGO, input="\n".join(commands) + "\nquit\n",
                         capture_output=True, text=True, check=True).stdout
    return [line[2:] for line in out.split("\n") if line.startswith("= ") and line[2:].strip()]


def row(game):
    moves, passes = game["moves"], game["counts"]["cleanup"] or len(game["moves"])
    config = game["config"]
    rzero = "B" if (game["first_mover"] == "a") == game["player_a"].startswith("az:") else "W"
    commands = [f"boardsize {config['size']}", f"komi {config['komi']}", "clear_board"]
    for ply, move in enumerate(moves):
        commands += [f"play {'BW'[ply % 2]} {move}", "estimate_score"]
        if ply == passes - 1:
            commands.append("final_score")
    said = answers(commands)
    at_passes = said.pop(passes)
    favoured = [p for p, s in enumerate(said) if s.startswith(rzero)]
    first_pass = next((p for p, m in enumerate(moves[:passes]) if m == "pass"), None)
    return [game["game_index"], rzero, max(favoured, default="-"), passes,
            "-" if first_pass is None else first_pass, at_passes, game["counts"]["rules"]]


def main(path):
    games = [json.loads(line) for line in open(path)]
    print("| game | rzero | last ply GNU Go's estimate favoured rzero | plies before the first "
          "two passes | GNU Go's first pass before them | GNU Go's count there | final (rules) |")
    print("|---|---|---|---|---|---|---|")
    for cells in sorted(row(g) for g in games):
        print("| " + " | ".join(str(c) for c in cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
