#!/usr/bin/env python3
"""Two-body verification through the command line: placed balls (`place`), prescribed motion
(`prescribe`) and the Potyondy–Cundall parallel bond (docs/model.md §2) against closed forms.

scenarios/two-body.toml bonds two placed balls A (id 0) and B (id 1) across a 20 µm gap along n,
holds A still and turns B. Each case below runs it with --set and reads the reactions of the
held balls from summary.json's `prescribed` block (the resultant force F and moment T of the
last cycle on each ball; docs/model.md §0.3: B receives F̄ and M̄ + (x_c − x_B) × F̄, A the
opposite with its own lever arm). With R̄ = λ̄ min(R_A, R_B), Ā = πR̄², Ī = πR̄⁴/4, J̄ = πR̄⁴/2,
k̄_n = Ē_c/(R_A + R_B), k̄_s = k̄_n/κ̄ (§2.1–2.2), lever arms a_A = R_A + g/2, a_B = R_B + g/2 and θ
the relative rotation ω t:
  bending, B turned about b ⊥ n, A still: the bond's moment M̄_b = T_B − (x_c − x_B) × F_B equals
    −k̄_n Ī θ b (beam theory M = k̄_n Ī θ); B's surface slides past A's by a_B θ, so F_B =
    k̄_s Ā a_B θ (b × n), T_B = −(k̄_n Ī + k̄_s Ā a_B²) θ b, T_A = (k̄_n Ī − k̄_s Ā a_A a_B) θ b;
  pure bending, opposite spins with ω_A a_A = ω_B a_B (docs/model.md §3.6; for unequal balls the
    ratio that keeps the contact points together): F = 0, T_B = −T_A = −k̄_n Ī θ b;
  twist, B turned about n: F = 0, T_B = −T_A = −k̄_s J̄ θ n (M_t = k̄_s J̄ θ);
  bending failure (σ̄_c = 5 MPa): σ̄_max = k̄_n R̄ θ_k after k steps (§2.4, β = 1), so the bond
    breaks in tension in the first step k* with k̄_n R̄ k* ω Δt ≥ σ̄_c, at the moment σ̄_c Ī/R̄
    (beam theory) reached within one step's increment; cracks.csv holds σ̄_max and τ̄_max;
  twist failure (c̄ = 2 MPa): τ̄_max = k̄_s R̄ θ_k, shear failure in the first step past c̄.
The strain and kinetic energies of the summary are checked too. Tolerance 1e-9 relative: the
centres never move, so n and the lever arms are constant and the bond update is linear in equal
increments; what remains is rounding over 1000 steps (~1e-13). A wrong factor (Ī for J̄, k̄_n
for k̄_s, R_A + R_B for 2R̄, a lever arm) is O(1).

Also: the held bending run resumed from a periodic checkpoint ends byte-identical (the flags,
velocities and spins are in the checkpoint), and scenarios/prescribed-release.toml: a ball held
at a velocity under gravity moves at exactly that velocity (its reaction is m g), and once
released falls freely from it; a ball given an initial velocity is free throughout.
Usage: check_two_body.py DEMBREAK SCENARIO_DIR WORK_DIR"""
import csv
import json
import math
import pathlib
import re
import shutil
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from checks import expect, finish, without_scenario_hash  # noqa: E402

dembreak, scenario_dir, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
work.mkdir(parents=True, exist_ok=True)
TWO_BODY = scenario_dir / "two-body.toml"
RELEASE = scenario_dir / "prescribed-release.toml"
TOL = 1e-9

# The values of two-body.toml.
R_A, R_B = 1e-3, 0.8e-3
X_A, X_B = (4e-3, 4e-3, 3e-3), (4.42e-3, 4.56e-3, 4.68e-3)
LAMBDA, CEMENT, KAPPA = 0.7, 20e9, 2.5
DENSITY, DT, STEPS = 2650.0, 1e-7, 1000
B_AXIS = (0.8, -0.6, 0.0)


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def scale(s, a):
    return tuple(s * x for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def close(got, want, scale_=None, tol=TOL):
    """|got − want| ≤ tol × scale (default |want|), for numbers and vectors."""
    if isinstance(want, (int, float)):
        return abs(got - want) <= tol * (abs(want) if scale_ is None else scale_)
    return norm(sub(got, want)) <= tol * (norm(want) if scale_ is None else scale_)


def fmt(v):
    return f"{v:.9e}" if isinstance(v, (int, float)) else "(" + ", ".join(f"{x:.9e}" for x in v) + ")"


def run(name, scenario, extra=()):
    out = work / name
    proc = subprocess.run([dembreak, "run", "--overwrite", str(scenario), "--out", str(out), "--quiet",
                           "--threads", "1", *extra], capture_output=True, text=True, timeout=300)
    expect(proc.returncode == 0, f"{name}: exit {proc.returncode} {proc.stderr.strip()[:400]}")
    summary = json.loads((out / "summary.json").read_text()) if proc.returncode == 0 else None
    return out, summary


def spin_set(stage, w):
    return ["--set", f"stages.{stage}.spin=[{w[0]!r}, {w[1]!r}, {w[2]!r}]"]


def held(summary):
    return {b["id"]: b for b in summary["prescribed"]["balls"]}


# Geometry and bond constants (docs/model.md §0.3, §2.1–2.2).
d = norm(sub(X_B, X_A))
n = scale(1.0 / d, sub(X_B, X_A))
gap = d - R_A - R_B
arm_a, arm_b = R_A + 0.5 * gap, R_B + 0.5 * gap
rbar = LAMBDA * min(R_A, R_B)
area = math.pi * rbar ** 2
inertia = math.pi * rbar ** 4 / 4.0
polar = math.pi * rbar ** 4 / 2.0
kn = CEMENT / (R_A + R_B)
ks = kn / KAPPA
b_axis = B_AXIS
mass_b = DENSITY * 4.0 / 3.0 * math.pi * R_B ** 3
spin_inertia_b = 0.4 * mass_b * R_B ** 2
mass_a = DENSITY * 4.0 / 3.0 * math.pi * R_A ** 3
spin_inertia_a = 0.4 * mass_a * R_A ** 2
print(f"  n = {fmt(n)}, gap {gap:.6e} m, R̄ {rbar:.6e} m, k̄_n {kn:.6e} Pa/m, k̄_s {ks:.6e} Pa/m")

results = []  # rows for the table in docs/verification.md


def geometry_ok(name, summary):
    h = held(summary)
    expect(summary["prescribed"]["count"] == 2 and set(h) == {0, 1},
           f"{name}: both balls are held ({summary['prescribed']['count']})")
    expect(close(h[0]["position_m"], X_A, 1.0, 1e-15) and close(h[1]["position_m"], X_B, 1.0, 1e-15),
           f"{name}: the centres stay where they were placed")
    expect(close(summary["time_s"], STEPS * DT, tol=1e-12), f"{name}: time {summary['time_s']} s = {STEPS} x {DT} s")
    expect(summary["bonds"]["installed"] == 1, f"{name}: one bond installed ({summary['bonds']['installed']})")
    st = {x["name"]: x for x in summary["stages"]}
    expect(st["pair"]["placed"] == 2 and st["pair"]["first_id"] == 0 and st["pair"]["last_id"] == 1
           and st["hold-a"]["ids"] == [0] and st["turn-b"]["ids"] == [1],
           f"{name}: ids 0 and 1 placed, the box selects A, the id list B")
    return h


# ---- bending: A still, B turned about b at 10 rad/s (θ = 1e-3 rad)
out, s = run("bending", TWO_BODY)
if s:
    h = geometry_ok("bending", s)
    w = 10.0
    theta = w * s["time_s"]
    f_b, t_b, t_a, f_a = h[1]["force_N"], h[1]["torque_Nm"], h[0]["torque_Nm"], h[0]["force_N"]
    m_bond = sub(t_b, cross(scale(-arm_b, n), f_b))  # T_B − (x_c − x_B) × F_B
    m_want = scale(-kn * inertia * theta, b_axis)
    f_want = scale(ks * area * arm_b * theta, cross(b_axis, n))
    expect(s["bonds"]["intact"] == 1, "bending: the bond is intact")
    expect(close(m_bond, m_want), f"bending: bond moment M_b {fmt(m_bond)} = -k_n I theta b {fmt(m_want)} N m")
    expect(close(f_b, f_want), f"bending: F_B {fmt(f_b)} = k_s A a_B theta (b x n) {fmt(f_want)} N")
    expect(close(f_a, scale(-1.0, f_want)), f"bending: F_A = -F_B {fmt(f_a)}")
    tb_want = scale(-(kn * inertia + ks * area * arm_b ** 2) * theta, b_axis)
    ta_want = scale((kn * inertia - ks * area * arm_a * arm_b) * theta, b_axis)
    expect(close(t_b, tb_want), f"bending: T_B {fmt(t_b)} = -(k_n I + k_s A a_B^2) theta b {fmt(tb_want)} N m")
    expect(close(t_a, ta_want), f"bending: T_A {fmt(t_a)} = (k_n I - k_s A a_A a_B) theta b {fmt(ta_want)} N m")
    energy = 0.5 * kn * inertia * theta ** 2 + 0.5 * ks * area * (arm_b * theta) ** 2
    expect(close(s["strain_energy_J"], energy), f"bending: strain energy {s['strain_energy_J']:.9e} = {energy:.9e} J")
    kinetic = 0.5 * spin_inertia_b * w ** 2
    expect(close(s["kinetic_energy_J"], kinetic, tol=1e-12),
           f"bending: kinetic energy {s['kinetic_energy_J']:.9e} = I_B w^2/2 {kinetic:.9e} J (placed mass)")
    results.append(("bending, A still (M̄_b)", norm(m_bond), norm(m_want)))
    results.append(("bending, A still (F̄_s)", norm(f_b), norm(f_want)))
    results.append(("bending, A still (T_B)", norm(t_b), norm(tb_want)))

# ---- pure bending: opposite spins about b, ω_A a_A = ω_B a_B, θ = 1e-3 rad
w_a, w_b = 10.0 * arm_b / (arm_a + arm_b), 10.0 * arm_a / (arm_a + arm_b)
out, s = run("pure-bending", TWO_BODY, spin_set("hold-a", scale(-w_a, b_axis)) + spin_set("turn-b", scale(w_b, b_axis)))
if s:
    h = geometry_ok("pure bending", s)
    theta = (w_a + w_b) * s["time_s"]
    m_want = kn * inertia * theta
    t_b, t_a = h[1]["torque_Nm"], h[0]["torque_Nm"]
    expect(close(t_b, scale(-m_want, b_axis)), f"pure bending: T_B = M_b {fmt(t_b)} = -k_n I theta b ({m_want:.9e} N m)")
    expect(close(t_a, scale(m_want, b_axis)), f"pure bending: T_A {fmt(t_a)} = +k_n I theta b")
    expect(norm(h[1]["force_N"]) <= TOL * m_want / arm_b and norm(h[0]["force_N"]) <= TOL * m_want / arm_b,
           f"pure bending: no force on the balls ({norm(h[1]['force_N']):.3e} N)")
    energy = 0.5 * kn * inertia * theta ** 2
    expect(close(s["strain_energy_J"], energy), f"pure bending: strain energy {s['strain_energy_J']:.9e} = {energy:.9e} J")
    kinetic = 0.5 * (spin_inertia_a * w_a ** 2 + spin_inertia_b * w_b ** 2)
    expect(close(s["kinetic_energy_J"], kinetic, tol=1e-12), f"pure bending: kinetic energy {s['kinetic_energy_J']:.9e} J")
    results.append(("pure bending, opposite spins (M̄_b)", norm(t_b), m_want))

# ---- twist: B turned about n at 13 rad/s (θ = 1.3e-3 rad)
spin_twist = (3.0, 4.0, 12.0)  # 13 n
out, s = run("twist", TWO_BODY, spin_set("turn-b", spin_twist))
if s:
    h = geometry_ok("twist", s)
    theta = dot(spin_twist, n) * s["time_s"]
    m_want = ks * polar * theta
    t_b, t_a = h[1]["torque_Nm"], h[0]["torque_Nm"]
    expect(close(t_b, scale(-m_want, n)), f"twist: T_B = M_t n {fmt(t_b)} = -k_s J theta n ({m_want:.9e} N m)")
    expect(close(t_a, scale(m_want, n)), f"twist: T_A {fmt(t_a)} = +k_s J theta n")
    expect(norm(h[1]["force_N"]) <= TOL * m_want / arm_b, f"twist: no force on B ({norm(h[1]['force_N']):.3e} N)")
    energy = 0.5 * ks * polar * theta ** 2
    expect(close(s["strain_energy_J"], energy), f"twist: strain energy {s['strain_energy_J']:.9e} = {energy:.9e} J")
    results.append(("twist (M̄_t)", norm(t_b), m_want))


def failure(name, extra, mode, rate, strength, stress_per_rad, bending):
    """The bond breaks in `mode` in the first step k* whose stress k·(stress_per_rad · rate · Δt)
    reaches `strength`."""
    out, s = run(name, TWO_BODY, extra)
    if not s:
        return
    per_step = stress_per_rad * rate * DT
    ratio = strength / per_step
    k_star = math.ceil(ratio)
    assert k_star < STEPS and min(ratio - math.floor(ratio), math.ceil(ratio) - ratio) > 1e-3, ratio
    rows = list(csv.DictReader(open(out / "cracks.csv")))
    expect(len(rows) == 1 and rows[0]["mode"] == mode and s["bonds"][f"broken_{mode}"] == 1,
           f"{name}: one bond failure, in {mode} ({[r['mode'] for r in rows]})")
    if len(rows) != 1:
        return
    row = rows[0]
    # The event carries the number of the cycle it happened in, as history.csv counts (docs/user-guide.md).
    expect(int(row["step"]) == k_star, f"{name}: fails in cycle {int(row['step'])}, closed form {k_star} "
                                           f"(strength / increment = {ratio:.4f})")
    stress = float(row["sigma_max_Pa" if mode == "tension" else "tau_max_Pa"])
    want = per_step * k_star
    expect(close(stress, want), f"{name}: stress at failure {stress:.9e} = {want:.9e} Pa")
    h = held(s)
    expect(norm(h[0]["torque_Nm"]) == 0.0 and norm(h[1]["torque_Nm"]) == 0.0 and s["strain_energy_J"] == 0.0,
           f"{name}: after the failure the balls carry nothing (the gap stays open)")
    moment = (kn * inertia if bending else ks * polar) * rate * DT * k_star
    moment_closed = strength * (inertia if bending else polar) / rbar
    expect(0.0 <= moment - moment_closed < moment / k_star,
           f"{name}: moment at failure {moment:.9e} N m, beam theory {moment_closed:.9e} N m (within one step)")
    results.append((f"{name}: failure step / moment", (k_star, moment), (ratio, moment_closed)))


failure("bending-failure", ["--set", "stages.cement.tensile_strength=5 MPa"], "tension", 10.0, 5e6, kn * rbar, True)
failure("twist-failure", spin_set("turn-b", spin_twist) + ["--set", "stages.cement.shear_strength=2 MPa"], "shear",
        13.0, 2e6, ks * rbar, False)

# ---- the same pair from a CSV file (B with an initial spin, which the prescribed one replaces):
# the same run, byte for byte. The positions are the inline run's own doubles (repr round-trips).
bending_run = work / "bending" / "summary.json"
placed = held(json.loads(bending_run.read_text())) if bending_run.exists() else {0: {"position_m": X_A}, 1: {"position_m": X_B}}
csv_file = work / "pair.csv"
csv_file.write_text("x,y,z,radius,wx,wy,wz\n" + "\n".join(
    ",".join(repr(v) for v in (*placed[i]["position_m"], r, *w))
    for i, r, w in ((0, R_A, (0.0, 0.0, 0.0)), (1, R_B, (1.0, 2.0, 3.0)))) + "\n")
text = TWO_BODY.read_text()
inline = text[text.index("balls = ["):text.index("]\n\n", text.index("balls = ["))] + "]"
from_file = work / "two-body-file.toml"
from_file.write_text(text.replace(inline, f'file = "{csv_file}"'))
out_file, s = run("from-file", from_file)
if s and bending_run.exists():
    # The two scenarios are written differently, so their hashes differ.
    inline_summary = json.loads(bending_run.read_text())
    expect(s["stages"][0]["placed"] == 2 and without_scenario_hash(s) == without_scenario_hash(inline_summary),
           "place from a CSV file: summary.json as the inline list's but for the scenario's hash")

# ---- resume inside the held cycling: byte-identical to the straight run
straight, s = run("resume-straight", TWO_BODY, ["--set", "output.checkpoint_interval=700"])
if s:
    ckpt = work / "resume-700.ckpt"
    shutil.copy(straight / "checkpoint.ckpt", ckpt)
    resumed, r = run("resume-resumed", TWO_BODY, ["--set", "output.checkpoint_interval=700", "--resume", str(ckpt)])
    if r:
        same = all((straight / f).read_bytes() == (resumed / f).read_bytes() for f in ("summary.json", "history.csv"))
        expect(same and "prescribed" in r, "resume from step 700: summary.json and history.csv byte-identical, balls "
                                           "still held")

# ---- release: held at a velocity under gravity, then free
G = (0.0, 0.0, -9.81)
DT_R = 5e-7
V_HELD = (0.01, -0.01, 0.02)
X0 = [(5e-3, 5e-3, 10e-3), (15e-3, 15e-3, 10e-3)]
V0 = [V_HELD, (0.02, 0.0, 0.0)]


def vtp_balls(path):
    """Positions and velocities by id from a VTK particles file (9 significant digits: positions
    of about 1 cm to 1e-10 m, against a gravity term of 1e-7 m)."""
    text = path.read_text()
    ids = [int(v) for v in re.search(r'Name="id"[^>]*>([^<]*)<', text).group(1).split()]
    vel = [float(v) for v in re.search(r'Name="velocity"[^>]*>([^<]*)<', text).group(1).split()]
    pts = [float(v) for v in re.search(r'Name="Points"[^>]*>([^<]*)<', text).group(1).split()]
    return {i: (tuple(pts[3 * k:3 * k + 3]), tuple(vel[3 * k:3 * k + 3])) for k, i in enumerate(ids)}


def free_flight(x, v, steps, dt):
    """Leapfrog under gravity alone (docs/model.md §3.3): v_k = v_0 + k g Δt, x_N = x_0 + Σ v_k Δt."""
    v_n = add(v, scale(steps * dt, G))
    x_n = add(add(x, scale(steps * dt, v)), scale(dt * dt * steps * (steps + 1) / 2, G))
    return x_n, v_n


out, s = run("release", RELEASE)
if s:
    st = {x["name"]: x for x in s["stages"]}
    expect(st["hold"]["balls"] == 1 and st["hold"]["ids"] == [0] and not st["hold"]["released"],
           f"release: the region selects ball 0 only ({st['hold']})")
    expect(st["let-go"]["released"] and st["let-go"]["ids"] == [0], "release: ball 0 released")
    expect("prescribed" not in s, "release: no ball held at the end, no prescribed block")
    held_state, free_state = vtp_balls(out / "vtk" / "held_particles.vtp"), vtp_balls(out / "vtk" / "free_particles.vtp")
    x_held = add(X0[0], scale(200 * DT_R, V_HELD))
    expect(close(held_state[0][0], x_held, 1.0, 1e-10) and close(held_state[0][1], V_HELD, tol=1e-8),
           f"release: held for 200 steps, ball 0 at x0 + v t {fmt(held_state[0][0])}, velocity {fmt(held_state[0][1])}")
    x1, v1 = free_flight(X0[1], V0[1], 200, DT_R)
    expect(close(held_state[1][0], x1, 1.0, 1e-10) and close(held_state[1][1], v1, tol=1e-8),
           f"release: ball 1 free under gravity meanwhile {fmt(held_state[1][0])}")
    x0f, v0f = free_flight(x_held, V_HELD, 300, DT_R)
    expect(close(free_state[0][0], x0f, 1.0, 1e-10) and close(free_state[0][1], v0f, tol=1e-8),
           f"release: released, ball 0 falls freely from its held velocity: {fmt(free_state[0][1])} = {fmt(v0f)}")
    x1, v1 = free_flight(X0[1], V0[1], 500, DT_R)
    expect(close(free_state[1][0], x1, 1.0, 1e-10) and close(free_state[1][1], v1, tol=1e-8),
           f"release: ball 1 free throughout {fmt(free_state[1][1])} = {fmt(v1)}")

out, s = run("still-held", RELEASE, ["--set", "stages.let-go.id_range=[1, 1]"])
if s:
    h = held(s)
    mass = 2500.0 * 4.0 / 3.0 * math.pi * 1e-3 ** 3
    expect(s["prescribed"]["count"] == 1 and set(h) == {0}, "still held: ball 0 only")
    expect(close(h[0]["force_N"], scale(mass, G), tol=1e-12) and close(s["prescribed"]["force_N"], scale(mass, G), tol=1e-12),
           f"still held: the reaction is m g = {fmt(scale(mass, G))} N for the ball's own density ({fmt(h[0]['force_N'])})")
    expect(close(h[0]["position_m"], add(X0[0], scale(500 * DT_R, V_HELD)), 1.0, 1e-15) and close(h[0]["velocity_m_per_s"], V_HELD, tol=1e-15),
           f"still held: at x0 + v t {fmt(h[0]['position_m'])}, velocity {h[0]['velocity_m_per_s']}")

print("\n| case | DEM | closed form | relative difference |")
for name, got, want in results:
    if isinstance(got, tuple):
        print(f"| {name} | step {got[0]}, {got[1]:.9e} N m | {want[0]:.4f} steps, {want[1]:.9e} N m | — |")
    else:
        print(f"| {name} | {got:.9e} | {want:.9e} | {abs(got - want) / want:.1e} |")
finish()
