"""The fused physics kernel's arithmetic beside what this machine's cores can do.

Counts the floating-point operations of one fish-step (one RK4 step of t_s for one fish) from the
source of `fishrl.physics.kernel`, computes the cores' FMA peak, measures fish-steps/s as
benchmarks/physics.py does and prints the achieved GFLOP/s and its share of the peak; below 25 %
it also measures what holds the kernel back:

    python benchmarks/physics_flops.py [--batch 4096] [--threads 2] [--seconds 1] [--fma-units 2]

Ends with one line per batch size: `B=<n> fish_steps_per_s=<x> gflop_per_s=<y> peak_pct=<z>`.
"""

from __future__ import annotations

import argparse
import ast
import inspect
import math
import os
import re
import subprocess
import textwrap
import time
from collections import Counter

import numba
import numpy as np
import torch
from physics import measure  # benchmarks/ is on sys.path when a script here runs

from fishrl.physics import SimConfig, kernel

PARTS = {
    "derivative": "derivative (RK4: 4 evaluations)",
    "rk4_combination": "RK4 combination",
    "per_step": "per-step overhead",
    "per_action_setup": "per-action setup / steps per action",
}
SPECIAL = ("div", "sqrt", "atan2", "atan", "cos", "sin")  # counted apart from the flops
OTHER = ("compare", "abs", "min/max", "neg")  # not flops either (selects, sign flips)
_TRANSCENDENTAL = {"sin", "cos", "tan", "atan", "atan2", "exp", "log", "tanh"}

# The path the default config (and the benchmark) takes through each branch, by the test's source.
DEFAULT_PATH = {
    "use_rk4": True,  # SimConfig.integrator = "rk4"
    "use_atan2": True,  # SimConfig.angle_of_attack = "atan2"
    "speed > 0.0": True,  # data: a moving fish (only the exact rest state takes the other side)
    "not per_muscle": False,  # SimConfig.heating = "per_muscle"
    "record": False,  # FishSimulator.advance(record=False)
}

# One derivative evaluation counted by hand, term by term: (flops, divisions, sqrt, transcendentals).
HAND_DERIVATIVE = {
    "muscles": (12, 0, 0, 0),  # a'', b'' (Eqs 4-7): 2 x (3 * + 3 +-)
    "joints": (24, 2, 4, 0),  # _joint x 2 (Eqs 1-3, 17-18): 2 x (4 + 2 + 5 + 1), 2 x (1 /, 2 sqrt)
    "signs": (4, 0, 0, 0),  # sin1, sin2, psi1_dot, psi2_dot
    "alpha": (5, 1, 1, 1),  # speed^2 3, vx / v and vy / v 2; 1 / speed, sqrt, atan2
    "forces": (10, 0, 0, 0),  # drag 4, lift 2, thrust 2 x 2 (Eqs 9-14)
    "fx/fy/tau": (22, 0, 0, 0),  # 7 + 7 + 8 (Eqs 15-16)
    "body": (15, 0, 0, 2),  # x', y' 3 + 3, vx', vy' 4 + 4, om' 1; cos, sin theta (Eq 8)
    "heat": (16, 0, 0, 0),  # T1'..T4' (Eq 6): 4 x 4
}
HAND_RK4 = 3 * 14 * 2 + 14 * 7  # three stage states s + h k; s + dt/6 (k1 + 2 k2 + 2 k3 + k4)
HAND_SETUP = (13 + 6 + 1, 11 + 1)  # _constants (13 *, 6 +, 11 /), half = 0.5 dt, sixth = dt / 6


class _SourceCounter:
    """Walks the kernel's functions as written, inlining the calls between them, and counts each
    operation times how often it runs, by part of the step."""

    def __init__(self) -> None:
        self.defs = {}
        for name in ("_advance_fish", "_derivative", "_joint", "_sign", "_constants"):
            tree = ast.parse(textwrap.dedent(inspect.getsource(getattr(kernel, name).py_func)))
            self.defs[name] = tree.body[0]
        self.counts = {part: Counter() for part in PARTS}
        self.calls = Counter()

    def run(self) -> None:
        self._body(self.defs["_advance_fish"].body, "per_action_setup", 1)

    def _body(self, stmts, part, mult):
        for node in stmts:
            if isinstance(node, ast.Assign | ast.Expr | ast.Return):
                self._expr(node.value, part, mult)
            elif isinstance(node, ast.AugAssign):
                self._binop(node.op, part, mult)
                self._expr(node.value, part, mult)
            elif isinstance(node, ast.If):
                self._expr(node.test, part, mult)
                self._body(node.body if DEFAULT_PATH[ast.unparse(node.test)] else node.orelse, part, mult)
            elif isinstance(node, ast.For):
                (arg,) = node.iter.args  # range(n)
                if isinstance(arg, ast.Name) and arg.id == "n_steps":  # the time loop: counts are per step
                    self._body(node.body, "per_step", 1)
                else:
                    inner = "rk4_combination" if part == "per_step" else part
                    self._body(node.body, inner, mult * arg.value)
            else:
                raise NotImplementedError(ast.unparse(node))

    def _binop(self, op, part, mult):
        kind = {ast.Add: "flop", ast.Sub: "flop", ast.Mult: "flop", ast.Div: "div"}[type(op)]
        self.counts[part][kind] += mult

    def _expr(self, node, part, mult):
        if isinstance(node, ast.BinOp):
            self._binop(node.op, part, mult)
            self._expr(node.left, part, mult)
            self._expr(node.right, part, mult)
        elif isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub) and not isinstance(node.operand, ast.Constant):
                self.counts[part]["neg"] += mult
            self._expr(node.operand, part, mult)
        elif isinstance(node, ast.Compare):
            self.counts[part]["compare"] += mult * len(node.ops)
            for sub in (node.left, *node.comparators):
                self._expr(sub, part, mult)
        elif isinstance(node, ast.IfExp):  # `_sign`: the selects' comparisons
            for sub in (node.test, node.body, node.orelse):
                self._expr(sub, part, mult)
        elif isinstance(node, ast.Tuple):
            for sub in node.elts:
                self._expr(sub, part, mult)
        elif isinstance(node, ast.Call):
            for sub in node.args:
                self._expr(sub, part, mult)
            name = node.func.attr if isinstance(node.func, ast.Attribute) else node.func.id
            if name in self.defs:
                self.calls[name] += mult
                self._body(self.defs[name].body, "derivative" if name == "_derivative" else part, mult)
            elif name == "sqrt" or name in _TRANSCENDENTAL:
                self.counts[part][name] += mult
            elif name == "abs":
                self.counts[part]["abs"] += mult
            elif name in ("min", "max"):
                self.counts[part]["min/max"] += mult * (len(node.args) - 1)
            elif name not in ("empty", "range"):
                raise NotImplementedError(ast.unparse(node))
        elif not isinstance(node, ast.Name | ast.Constant | ast.Subscript | ast.Attribute):
            raise NotImplementedError(ast.unparse(node))  # subscripts: integer index arithmetic only


def fish_step_counts() -> dict:
    """Operations of one fish-step by part and kind, from the kernel's source on the default path.

    Parts: `derivative`, `rk4_combination`, `per_step`, `per_action_setup` (spread over the
    steps of an action) and `total`; kinds: `flop` (+, -, *), `div`, `sqrt`, the transcendentals
    by name and the non-flops `compare`, `abs`, `min/max`, `neg`. Also `derivative_calls` per step.
    Constants numba folds (2.0 * l1 * l2 ...) are counted as written.
    """
    counter = _SourceCounter()
    counter.run()
    steps = SimConfig().steps_per_action
    parts = {part: dict(c) for part, c in counter.counts.items()}
    parts["per_action_setup"] = {k: v / steps for k, v in parts["per_action_setup"].items()}
    total = Counter()
    for c in parts.values():
        total.update(c)
    parts["total"] = dict(total)
    parts["derivative_calls"] = counter.calls["_derivative"]
    parts["steps_per_action"] = steps
    return parts


def _check_by_hand(counts: dict) -> str:
    """The hand table against the source walk; raises if they disagree."""
    deriv = [sum(col) for col in zip(*HAND_DERIVATIVE.values())]
    d, n = counts["derivative"], counts["derivative_calls"]
    walked = [d.get("flop", 0) / n, d.get("div", 0) / n, d.get("sqrt", 0) / n]
    walked.append(sum(d.get(k, 0) for k in _TRANSCENDENTAL) / n)
    setup = counts["per_action_setup"]
    steps = counts["steps_per_action"]
    assert walked == deriv, (walked, deriv)
    assert counts["rk4_combination"].get("flop", 0) == HAND_RK4
    assert (round(setup.get("flop", 0) * steps), round(setup.get("div", 0) * steps)) == HAND_SETUP
    terms = " + ".join(f"{k} {v[0]}" for k, v in HAND_DERIVATIVE.items())
    return (
        f"hand table agrees: derivative {deriv[0]} = {terms} ({deriv[1]} /, {deriv[2]} sqrt, "
        f"{deriv[3]} transc.); RK4 {HAND_RK4} = 3 x 14 x 2 + 14 x 7; setup {HAND_SETUP[0]} flops + "
        f"{HAND_SETUP[1]} / per action"
    )


def _clock_mhz() -> tuple[float, str]:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        out = ""
    for key in ("CPU max MHz", "CPU MHz"):
        m = re.search(rf"^{key}:\s*([\d.]+)", out, re.M)
        if m:
            return float(m.group(1)), f'lscpu "{key}"'
    with open("/proc/cpuinfo") as f:
        m = re.search(r"^cpu MHz\s*:\s*([\d.]+)", f.read(), re.M)
    return float(m.group(1)), '/proc/cpuinfo "cpu MHz"; lscpu gives none'


def _vector_bits() -> tuple[int, str]:
    with open("/proc/cpuinfo") as f:
        m = re.search(r"^flags\s*:(.*)$", f.read(), re.M)
    flags = set(m.group(1).split()) if m else set()
    for flag, bits in (("avx512f", 512), ("avx2", 256), ("fma", 256), ("sse", 128)):
        if flag in flags:
            return bits, flag
    return 64, "no vector flags"


def peak_flops(precision: str = "float32", fma_units: int = 2) -> tuple[float, str]:
    """FMA peak of the cores this process may run on (FLOP/s) and how it was computed."""
    cores = len(os.sched_getaffinity(0))
    mhz, clock_src = _clock_mhz()
    bits, flag = _vector_bits()
    lanes = bits // (32 if precision == "float32" else 64)
    peak = cores * mhz * 1e6 * lanes * 2 * fma_units
    return peak, (
        f"{cores} cores x {mhz:.0f} MHz ({clock_src}) x {lanes} {precision} lanes ({flag}) x 2 (FMA) "
        f"x {fma_units} FMA units = {peak / 1e9:.0f} GFLOP/s"
    )


def _asm_profile(dtype: str) -> Counter:
    """FP instruction mix of `_advance_fish` as numba compiles it (an uncached copy: cached code
    cannot be inspected), native body only."""
    arr = numba.types.float32 if dtype == "float32" else numba.types.float64
    t = numba.types
    sig = (t.int64, arr[:, ::1], arr[:, ::1], arr[:, ::1], t.int64, t.float64, t.boolean, t.boolean, t.boolean)
    fn = numba.njit((*sig, arr[:, :, ::1]), fastmath=kernel._FAST)(kernel._advance_fish.py_func)
    asm = fn.inspect_asm(fn.signatures[0])
    body = re.split(r"^(_ZN\w*_advance_fish\w*):$", asm, flags=re.M)
    native = next((body[i + 1] for i in range(1, len(body), 2) if not body[i].startswith("_ZN7cpython")), asm)
    mix = Counter()
    for line in native.splitlines():
        parts = line.split()
        if not parts:
            continue
        m = re.fullmatch(r"v?(add|sub|mul|div|sqrt|f?n?m(?:add|sub)\d*)(ss|sd|ps|pd)", parts[0])
        if m:
            kind = "fma" if m.group(1).startswith(("fm", "fnm")) else m.group(1)
            width = re.search(r"%([xyz]mm)", line)
            mix[f"{kind} {m.group(2)}" + (f" {width.group(1)}" if m.group(2) in ("ps", "pd") and width else "")] += 1
        elif parts[0].startswith("call"):
            mix["call"] += 1
        elif parts[0] in ("vmovsd", "vmovss") and "(" in line:
            mix["memory move"] += 1
    return mix


@numba.njit(fastmath=kernel._FAST)
def _specials(x, chained):
    """One derivative's non-flop work (3 /, 5 sqrt, atan2, cos, sin) per element, laid out as in
    the derivative (independent joints, speed and heading); `chained` feeds each result into the
    next as the RK4 stages do, otherwise the elements are independent."""
    y, total = 0.5, 0.0
    for i in range(x.shape[0]):
        v = y if chained else x[i]
        r = v / math.sqrt(v + 0.1) + v / math.sqrt(v + 0.2) + 1.0 / math.sqrt(v + 0.3)
        r += math.sqrt(v) + math.sqrt(v + 0.4) + math.atan2(v, 1.5) + math.cos(v) + math.sin(v)
        y = 0.5 + 1e-3 * r
        total += y
    return total


def _cycles_per_specials(mhz: float, chained: bool, n: int = 100_000) -> float:
    x = np.random.default_rng(0).uniform(0.1, 1.0, n)
    _specials(x[:10], chained)
    best = math.inf
    for _ in range(9):  # the best of 9: the cores are shared
        start = time.perf_counter()
        _specials(x, chained)
        best = min(best, time.perf_counter() - start)
    return best / n * mhz * 1e6


def _explain(rate: float, counts: dict, args, mhz: float) -> None:
    """Measures what keeps the kernel below a quarter of the peak and prints it."""
    flops = counts["total"]["flop"]
    cfg1 = SimConfig(backend="numba", precision=args.precision, num_threads=1)
    one = measure(4096, cfg1, args.seconds)["fish_steps_per_s"]
    single = measure(1, cfg1, args.seconds)["fish_steps_per_s"]
    cyc = mhz * 1e6 / one
    core_peak = _lanes(args.precision) * 2 * args.fma_units
    print("why below 25 %:")
    print(
        f"  B=4096: {1e9 / one:.0f} ns = {cyc:.0f} cycles per fish-step on 1 thread "
        f"({flops * one / (mhz * 1e6):.2f} flop/cycle; the core's peak is {core_peak}); {args.threads} threads "
        f"{rate / one:.2f}x of 1 (load average {os.getloadavg()[0]:.1f} on {len(os.sched_getaffinity(0))} cores)"
    )
    print(
        f"  B=1: {1e9 / single:.0f} ns per fish-step (1 thread): the python call per action costs "
        f"{1e6 * counts['steps_per_action'] * (1 / single - 1 / one):.1f} us, which B=4096 spreads over 4096 fish"
    )
    mix = _asm_profile(args.precision)
    scalar = {k: v for k, v in mix.items() if k.endswith(("ss", "sd"))}
    packed = {k: v for k, v in mix.items() if " p" in k}
    f64 = sum(v for k, v in scalar.items() if k.endswith("sd"))
    static = sum(v * (2 if k.startswith("fma") else 1) for k, v in scalar.items() if not k.startswith(("div", "sqrt")))
    print(
        f"  compiled _advance_fish: {sum(scalar.values())} scalar FP instructions "
        f"({', '.join(f'{k} {v}' for k, v in sorted(scalar.items()))}) = {static} flops statically (all "
        f"branches, both integrators; FMA = 2), {sum(packed.values())} packed{' ' + str(packed) if packed else ''}, "
        f"{mix['call']} calls (libm atan2/sin/cos among them; a call clobbers every xmm register) and "
        f"{mix['memory move']} scalar loads/stores"
    )
    if not packed:
        print(
            f"  -> no SIMD: {100 * f64 / max(sum(scalar.values()), 1):.0f} % of the FP instructions are scalar"
            " float64 (the kernel computes in float64: `s = np.empty(14)`); each fish's"
            f" {counts['steps_per_action']} x {counts['derivative_calls']} derivatives are one serial chain and"
            " the only loop across fish (prange, over per-fish state rows) holds the time loop, which LLVM"
            " does not vectorize"
        )
    chain, free = _cycles_per_specials(mhz, True), _cycles_per_specials(mhz, False)
    per_deriv = cyc / counts["derivative_calls"]
    print(
        f"  one derivative's 3 / + 5 sqrt + atan2 + cos + sin: {chain:.0f} cycles chained, {free:.0f} "
        f"independent; the kernel spends {per_deriv:.0f} cycles per derivative (RK4 combination included):"
        f" the specials' latency is {100 * chain / per_deriv:.0f} % of it"
    )
    scalar_peak = 2 * args.fma_units * len(os.sched_getaffinity(0)) * mhz * 1e6
    print(
        f"  scalar FMA code could reach at most {scalar_peak / 1e9:.0f} GFLOP/s "
        f"({100 / _lanes(args.precision):.2f} % of the peak); the kernel reaches "
        f"{100 * rate * flops / scalar_peak:.0f} % of that"
    )


def _lanes(precision: str) -> int:
    return _vector_bits()[0] // (32 if precision == "float32" else 64)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, nargs="+", default=[4096])
    parser.add_argument("--threads", type=int, default=len(os.sched_getaffinity(0)))
    parser.add_argument("--seconds", type=float, default=1.0, help="minimum timing per measurement")
    parser.add_argument("--precision", default="float32", choices=["float32", "float64"])
    parser.add_argument("--fma-units", type=int, default=2, help="FMA pipes per core")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    cfg = SimConfig(backend="numba", precision=args.precision, num_threads=args.threads)

    counts = fish_step_counts()
    print(
        f"# fish-step: RK4, t_s={cfg.t_s}, {counts['steps_per_action']} steps per action; default path "
        "(atan2 angle of attack, moving fish, per-muscle heating); counted from kernel.py as written"
    )
    cols = (*SPECIAL, *OTHER)
    print(f"{'part':38s} {'flops':>6} " + " ".join(f"{k:>7}" for k in cols))
    for part in (*PARTS, "total"):
        c = counts[part]
        print(f"{PARTS.get(part, 'total'):38s} {c.get('flop', 0):6g} " + " ".join(f"{c.get(k, 0):7g}" for k in cols))
    print(_check_by_hand(counts))

    peak, how = peak_flops(args.precision, args.fma_units)
    peak64, _ = peak_flops("float64", args.fma_units)
    print(f"peak: {how}")
    print(
        f"  assumes {args.fma_units} full-width FMA pipes per core (Zen 4 double-pumps AVX-512, some Xeons "
        "have one 512-bit FMA unit: --fma-units 1)"
    )
    flops = counts["total"]["flop"]
    print(f"{'B':>6} {'fish-steps/s':>14} {'GFLOP/s':>8} {'% of peak':>10} {'% of float64 peak':>18}")
    rows = []
    for batch in args.batch:
        rate = measure(batch, cfg, args.seconds)["fish_steps_per_s"]
        rows.append((batch, rate))
        print(
            f"{batch:>6} {rate:>14,.0f} {rate * flops / 1e9:>8.2f} {100 * rate * flops / peak:>10.2f} "
            f"{100 * rate * flops / peak64:>18.2f}",
            flush=True,
        )
    rate = dict(rows).get(4096) or measure(4096, cfg, args.seconds)["fish_steps_per_s"]
    if rate * flops / peak < 0.25:
        _explain(rate, counts, args, _clock_mhz()[0])
    for batch, r in rows:
        print(
            f"B={batch} fish_steps_per_s={r:.0f} gflop_per_s={r * flops / 1e9:.2f} "
            f"peak_pct={100 * r * flops / peak:.2f}"
        )


if __name__ == "__main__":
    main()
