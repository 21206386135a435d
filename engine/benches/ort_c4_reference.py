"""ONNX Runtime reference for the connect-four 5x64 AlphaZero net: 2x6x7 input, 5 residual blocks of
64 channels, batch norm folded into the convolution biases (as rzero's fused inference net does),
a 2-channel policy head to 7 moves and a 1-channel value head through 64 units to tanh. Built with
the onnx helper API; random weights, 0/1 inputs. Run it beside rzero's network bench, in the
same minutes, to get a same-machine ratio.

Setup: python3 -m venv venv && venv/bin/pip install onnxruntime onnx numpy
Usage: venv/bin/python ort_c4_reference.py THREADS [c4|go]
Prints: INFER,ort-tTHREADS,NET,BATCH,positions_per_second (best of 5 one-second trials)

Copied into rzero from the project's shared bench folder, unchanged but for the optional second
argument: `go` builds the Go 9x9 6x64 net instead (17x9x9 input, 6 blocks, 82 moves), and for
the tag NET in its output (c4_c64b5 in the original). ort_compare.py runs it beside rzero's bench."""
import sys, time, statistics
import numpy as np, onnx, onnxruntime as ort
from onnx import helper, TensorProto, numpy_helper

def build(planes=2, h=6, w=7, c=64, blocks=5, policy=7, seed=0):
    rng = np.random.default_rng(seed); inits, nodes = [], []
    def t(name, arr): inits.append(numpy_helper.from_array(arr.astype(np.float32), name)); return name
    def conv(x, cin, cout, k, name):
        W = t(name + ".w", rng.normal(0, (2.0 / (cin * k * k)) ** 0.5, (cout, cin, k, k)))
        B = t(name + ".b", rng.normal(0, 0.01, (cout,)))
        nodes.append(helper.make_node("Conv", [x, W, B], [name], pads=[k // 2] * 4, kernel_shape=[k, k])); return name
    def relu(x, name): nodes.append(helper.make_node("Relu", [x], [name])); return name
    x = relu(conv("x", planes, c, 3, "stem"), "stem.r")
    for i in range(blocks):
        y = relu(conv(x, c, c, 3, f"b{i}.a"), f"b{i}.ar")
        y = conv(y, c, c, 3, f"b{i}.b")
        nodes.append(helper.make_node("Add", [y, x], [f"b{i}.s"])); x = relu(f"b{i}.s", f"b{i}.r")
    p = relu(conv(x, c, 2, 1, "pc"), "pc.r"); nodes.append(helper.make_node("Flatten", [p], ["pf"]))
    nodes.append(helper.make_node("Gemm", ["pf", t("pw", rng.normal(0, .05, (2 * h * w, policy))), t("pb", np.zeros(policy))], ["p"]))
    v = relu(conv(x, c, 1, 1, "vc"), "vc.r"); nodes.append(helper.make_node("Flatten", [v], ["vf"]))
    nodes.append(helper.make_node("Gemm", ["vf", t("v1w", rng.normal(0, .05, (h * w, 64))), t("v1b", np.zeros(64))], ["v1"]))
    relu("v1", "v1r")
    nodes.append(helper.make_node("Gemm", ["v1r", t("v2w", rng.normal(0, .05, (64, 1))), t("v2b", np.zeros(1))], ["v2"]))
    nodes.append(helper.make_node("Tanh", ["v2"], ["v"]))
    g = helper.make_graph(nodes, "az", [helper.make_tensor_value_info("x", TensorProto.FLOAT, ["b", planes, h, w])],
                          [helper.make_tensor_value_info("p", TensorProto.FLOAT, ["b", policy]),
                           helper.make_tensor_value_info("v", TensorProto.FLOAT, ["b", 1])], inits)
    m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 17)]); m.ir_version = 8
    return m.SerializeToString()

def main():
    threads = int(sys.argv[1])
    net = sys.argv[2] if len(sys.argv) > 2 else "c4"
    shape = {"c4": dict(planes=2, h=6, w=7, blocks=5, policy=7),
             "go": dict(planes=17, h=9, w=9, blocks=6, policy=82)}[net]
    tag = net
    so = ort.SessionOptions(); so.intra_op_num_threads = threads; so.inter_op_num_threads = 1
    so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    sess = ort.InferenceSession(build(**shape), so, providers=["CPUExecutionProvider"])
    rng = np.random.default_rng(0)
    for b in [1, 16, 64, 256]:
        x = (rng.random((b, shape["planes"], shape["h"], shape["w"])) < 0.3).astype(np.float32)
        for _ in range(3): sess.run(None, {"x": x})
        rates = []
        for _ in range(5):
            n, t0 = 0, time.perf_counter()
            while time.perf_counter() - t0 < 1.0:
                sess.run(None, {"x": x}); n += b
            rates.append(n / (time.perf_counter() - t0))
        print(f"INFER,ort-t{threads},{tag},{b},{max(rates):.0f}", flush=True)

main()
