#!/usr/bin/env bash
# Regenerates the SGF records of this folder with GNU Go 3.8 (`gnugo` on the PATH), from the
# repository root: `bash data/go/sgf/make.sh`. GNU Go writes every file itself: the game records
# with `-o` in its ASCII mode, the position with its GTP `printsgf`. Only the GN and DT lines
# (a random seed's name and the date) differ between runs.
set -euo pipefail
cd "$(dirname "$0")"
gnugo=(gnugo --chinese-rules --positional-superko --level 1)

# Games 0, 2 and 10 of ../go7x7_positional_superko.jsonl.gz, their moves forced one by one.
for game in 0 2 10; do
  zcat ../go7x7_positional_superko.jsonl.gz | python3 -c "
import json, sys
for line in sys.stdin:
    g = json.loads(line)
    if g['game'] == $game:
        print('\n'.join('force ' + m['vertex'] for m in g['moves']))
        print('quit')
" | "${gnugo[@]}" --mode ascii --boardsize 7 --komi 7.5 -o "gnugo_7x7_game$game.sgf" >/dev/null
done

# The final position of game 0 as setup stones (AB, AW, PL): GNU Go's printsgf.
printf 'loadsgf gnugo_7x7_game0.sgf\nprintsgf gnugo_7x7_game0_position.sgf\nquit\n' |
  "${gnugo[@]}" --mode gtp >/dev/null

# GNU Go against itself, to two passes: 9x9 with 3 handicap stones, and an even game.
printf 'play 400\nquit\n' |
  "${gnugo[@]}" --mode ascii --boardsize 9 --handicap 3 --komi 0.5 --seed 7 \
    -o gnugo_9x9_handicap3.sgf >/dev/null
printf 'play 400\nquit\n' |
  "${gnugo[@]}" --mode ascii --boardsize 9 --komi 7.5 --seed 1 -o gnugo_9x9_even.sgf >/dev/null
