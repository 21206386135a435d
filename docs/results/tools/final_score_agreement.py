#!/usr/bin/env python3
"""Whether rzero's GTP `final_score` agrees with GNU Go's where dead stones are still on the board.

Usage: python3 docs/results/tools/final_score_agreement.py PLAY PLAYER MATCH.jsonl...

PLAY is the `play` binary, PLAYER the spec `play --gtp` runs (`az:arena/models/go9` judges the
dead by its ownership head, `mcts` by Monte Carlo playouts). MATCH.jsonl are `arena` records of
Go games against GNU Go that were cleaned up: at the first two passes (`counts.cleanup`) the
dead stones are still on the board, and GNU Go's `final_score` of the cleaned-up end
(`counts.engine`) is the count those stones' removal gives. For each game the position before the
cleanup is set up over GTP and `final_score` asked; prints one row per game, then the totals.
"""
import json
import subprocess
import sys


def final_score(play, player, game):
    """`final_score` of `play --gtp --player PLAYER` at the game's first two passes."""
    config = game["config"]
    commands = [f"boardsize {config['size']}", f"komi {config['komi']}", "clear_board"]
    for ply, move in enumerate(game["moves"][: game["counts"]["cleanup"]]):
        commands.append(f"play {'BW'[ply % 2]} {move}")
    commands += ["final_score", "quit"]
    out = subprocess.run([play, "--game", "go", "--size", str(config["size"]), "--gtp",
                          "--player", player], input="\n".join(commands) + "\n",
                         capture_output=True, text=True, check=True).stdout
    answers = [line[2:] for line in out.split("\n") if line.startswith("=")]
    return answers[-2]


def main():
    play, player, files = sys.argv[1], sys.argv[2], sys.argv[3:]
    same = winner = total = 0
    for path in files:
        for line in open(path):
            game = json.loads(line)
            if not game.get("counts") or game["counts"].get("cleanup") is None:
                continue
            ours = final_score(play, player, game)
            gnugo = game["counts"]["engine"].replace(".0", "")
            total += 1
            same += ours == gnugo
            winner += ours[0] == gnugo[0]
            print(f"| {path.split('/')[-1]} {game['game_index']} | {ours} | {gnugo} |")
    print(f"{player}: {same}/{total} equal to GNU Go's count, {winner}/{total} the same winner")


if __name__ == "__main__":
    main()
