"""rzero's inference speed beside ONNX Runtime's on the same nets, measured in the same minutes.

Setup (once): python3 -m venv venv && venv/bin/pip install onnxruntime onnx numpy
Usage, from the repository root: venv/bin/python engine/benches/ort_compare.py [ROUNDS] [NETS]
  ROUNDS: rounds to run (default 3); NETS: c4, go or c4,go (default c4,go).

Each round runs, per net, rzero's network bench (`cargo bench -p rzero-engine --bench network --
--csv --only NET`: best of 5 one-second trials per figure) and then ort_c4_reference.py at one and
two threads (best of 5 one-second trials), back to back. The table keeps each figure's best over
the rounds, which discounts the moments other processes took the CPU, and shows rzero / ORT.
With BENCH=PATH in the environment, the already built bench binary PATH runs instead of cargo.
"""
import os, subprocess, sys
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))


def lines(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("INFER,"):
            _, who, net, batch, rate = line.split(",")
            yield who, net, int(batch), float(rate)


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    nets = (sys.argv[2] if len(sys.argv) > 2 else "c4,go").split(",")
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print(f"CPU: {cpu}, {os.cpu_count()} cores; load before: {os.getloadavg()}", flush=True)
    best = defaultdict(float)
    for r in range(rounds):
        for net in nets:
            cargo = ["cargo", "bench", "-q", "-p", "rzero-engine", "--bench", "network", "--"]
            bench = ([os.environ["BENCH"]] if "BENCH" in os.environ else cargo) + ["--csv", "--only", net]
            runs = [bench] + [[sys.executable, os.path.join(HERE, "ort_c4_reference.py"), str(t), net] for t in (1, 2)]
            for cmd in runs:
                for who, tag, batch, rate in lines(cmd):
                    best[who, tag, batch] = max(best[who, tag, batch], rate)
        print(f"round {r + 1}/{rounds} done; load {os.getloadavg()}", flush=True)
    print()
    print("| net | batch | rzero 1 thread | ORT 1 thread | ratio | rzero 2 threads | ORT 2 threads | ratio "
          "| rzero 2 workers | before: tensors 1 thread | before: tensors 2 threads |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for net in nets:
        for batch in (1, 16, 64, 256):
            g = lambda who: best[who, net, batch]
            ratio = lambda a, b: f"{g(a) / g(b):.2f}x" if g(b) else "-"
            print(f"| {net} | {batch} | {g('rzero-t1'):.0f} | {g('ort-t1'):.0f} | {ratio('rzero-t1', 'ort-t1')} "
                  f"| {g('rzero-t2'):.0f} | {g('ort-t2'):.0f} | {ratio('rzero-t2', 'ort-t2')} "
                  f"| {g('rzero-2workers'):.0f} | {g('tensors-t1'):.0f} | {g('tensors-t2'):.0f} |")
    print(f"\nload after: {os.getloadavg()}")


main()
