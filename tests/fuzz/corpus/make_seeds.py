#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz (run from anywhere; rewrites the seed-* files only).

json_lines/: first line the subcommand, then JSON lines as `ftwire model|sim` reads them.
config/:     YAML configuration files.
rdt/:        datagram sequences for fuzz_rdt: per datagram a 2-byte big-endian length, then the bytes.
Files named regress-* are inputs that once failed (kept by hand, never rewritten here).
"""
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(sub, name, data):
    os.makedirs(os.path.join(HERE, sub), exist_ok=True)
    with open(os.path.join(HERE, sub, "seed-" + name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# ---------------------------------------------------------------- json_lines
WIRE = {"c": [0.042, 0.055, 0.055], "L": 0.82}
A = [0.03, 0.1, 0.05, -0.6, 0.4, -0.2]
# tip pose and 11 points of WIRE at A (ftwire model forward)
TIP = [[0.41247347702078946, 0.7176613814812418, -0.5610951543943462, 0.7008691060175527], [-0.8456682576940904, 0.5306507528290427, 0.05705240091889738, -0.24611201771602828], [0.3386898709483657, 0.45096775943786216, 0.8257828111946712, -0.09333221846289785], [0.0, 0.0, 0.0, 1.0]]
MARKERS = [[0.0, 0.0, 0.0], [0.0816941465246026, 0.002453746489395303, -0.0056942435598004056], [0.1620973848746834, 0.007263647105734013, -0.02088109094634281], [0.24113100074965008, 0.010444854316443566, -0.04243218109284405], [0.31928581744130446, 0.008007660523510473, -0.06702686801578836], [0.39668954907137277, -0.003767691857544691, -0.09117945734771661], [0.4723376763012457, -0.02785256540040465, -0.1112479660048377], [0.5437979218962635, -0.06575460429073117, -0.12368590577268358], [0.607650244393109, -0.11686479943984748, -0.1256151237596243], [0.6606184591835478, -0.1783841249849355, -0.11547826878309386], [0.7008691060175527, -0.24611201771602828, -0.09333221846289785]]


def lines(sub, *objs):
    return sub + "\n" + "".join((o if isinstance(o, str) else json.dumps(o)) + "\n" for o in objs)


def w(**kw):
    d = dict(WIRE)
    d.update(kw)
    return d


write("json_lines", "forward", lines("forward", w(a=A, points=11)))
write("json_lines", "forward-options",
      lines("forward", w(a=A, points=2, integrator="lie_rk4"), w(a=A, points=5, integrator="cvode"),
            w(a=A, u_rest=[0, 0, 2.5], radius=0.0015), w(a=A, integrator="euler")))
write("json_lines", "forward-errors",
      lines("forward", '{"c": [0.042, 0.055, 0.055], "L": 0.82, "a": [NaN, 0, 0, 0, 0, 0]}',
            w(a=[1, 2, 3]), w(c=[0.042, 0, 0.055], a=A), w(L=-1, a=A), w(a=[0.1, 0, 0, -0.5, 0, 0]),
            "[1, 2, 3]", '{"c": [0.042', "", "   ", w(a=A, points=1), w(a=A, points=1.5)))
write("json_lines", "shoot", lines("shoot", w(b=TIP, seed=[x * 1.05 for x in A])))
write("json_lines", "shoot-errors",
      lines("shoot", w(b=TIP), w(b=TIP[:3], seed=A), w(b=[[1, 0, 0, 0]] * 4, seed=A),
            w(b=TIP, seed=[0.1, 0, 0, -0.5, 0, 0])))
write("json_lines", "fit", lines("fit", w(markers=MARKERS), w(markers=MARKERS, ordered=False, seed=A)))
write("json_lines", "fit-errors",
      lines("fit", w(markers=[[0, 0, 0]]), w(markers=[[0, 0]]), w(markers="x"), w(markers=MARKERS, ordered=1)))
write("json_lines", "equilibrium",
      lines("equilibrium", w(rho_a=0.05, gravity=[0, 0, 0], b=TIP, seed=[x * 1.03 for x in A], points=11),
            # a seed keeps it fast: without one solve_cold takes ~3 s (gravity-free global start)
            {"preset": "nitinol-3mm-820", "b": TIP, "points": 5, "seed": [0.15, 0.53, 0.25, -2.97, 2.0, -1.21],
             "base": [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0.2], [0, 0, 0, 1]]}))
write("json_lines", "equilibrium-errors",
      lines("equilibrium", {"preset": "no-such-wire", "b": 1}, {"preset": "nitinol-2mm-820", "b": TIP, "x": 1},
            {"c": [1, 1, 1]}, {"preset": "nitinol-2mm-820", "b": TIP,
                               "base": [[1, 0, 0, 0], [0, 2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]},
            {"preset": "nitinol-2mm-820", "b": [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}))

# ---------------------------------------------------------------- config
write("config", "demo", """# as `ftwire demo` writes it
dds: {domain_id: 42}
ftwire-sim:
  mode: lockstep
  tick: 0.01
  truth_rate_hz: 50
  world:
    seed: 1
    wire: {preset: nitinol-3mm-820}
    truth_points: 41
    sensor: {cross_talk: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]], quadratic: [0, 0, 0, 0, 0, 0]}
    arm: {max_linear_speed: 0.15, max_angular_speed: 1.0, position_noise_std: 0.01, rotation_noise_std_deg: 3, noise_model: pose_field}
ftwire-sensing:
  driver: sim
  pipeline:
    frame: {preset: reference_hardware}
    gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.06]}
    tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}
    filter: {type: butterworth2, cutoff_hz: 20, rate_hz: 100}
ftwire-shape:
  points: 41
  nominal: {c: [0.214, 0.278, 0.278], length: 0.82}
  collision: {enabled: false}
ftwire-arm: {samples: 10, tolerance: 0.05}
""")
write("config", "security", """dds:
  domain_id: 7
  profiles_file: deploy/dds/profiles.xml
  discovery_server: 127.0.0.1:11811
  security:
    enabled: true
    identity_ca: ca.pem
    identity_certificate: cert.pem
    private_key: key.pem
    permissions_ca: ca.pem
    governance: gov.p7s
    permissions: perm.p7s
""")
write("config", "anchors", """base: &b {domain_id: 3, profiles_file: "x.xml"}
dds:
  <<: *b
  domain_id: 4
ftwire-sim:
  world: &w
    seed: 2
    list: [1, 2.5, -3e-2, .inf, .nan, 0x1F, 0o17]
  copy: *w
""")
write("config", "types", """dds: {domain_id: "7"}
a: ~
b: null
c: [1, 2, 3]
d: {x: 1}
e: "quoted: value"
f: 'single ''q'''
g: |
  multi
  line
h: >-
  folded
  text
i: !!str 123
j: !custom tag
k: 2001-12-14t21:59:43.10-05:00
"key with spaces": yes
? complex
: value
""")
write("config", "empty", "")
write("config", "not-a-map", "- 1\n- 2\n")
write("config", "malformed", "dds: {domain_id: [1, 2\nftwire-sim: : :\n")
write("config", "multi-doc", "dds: {domain_id: 1}\n---\ndds: {domain_id: 2}\n...\n")
write("config", "cyclic-alias", "a: &x [*x, *x, {k: *x}]\nb: *x\n")  # an alias inside its own anchor

# ---------------------------------------------------------------- rdt
def record(seq, status=0, counts=(0, 0, 0, 0, 0, 0)):
    return struct.pack(">III6i", seq, seq * 10 & 0xFFFFFFFF, status, *counts)


def dgrams(*ds):
    return b"".join(struct.pack(">H", len(d)) + d for d in ds)


write("rdt", "stream", dgrams(*(record(s, 0, (1000 * s, -2000, 3000, 40, -50, 60)) for s in range(1, 6))))
write("rdt", "gaps-reorder-dup",
      dgrams(record(1), record(2), record(5), record(4), record(5), bytes([1, 2, 3] + [0] * 17), bytes(37),
             record(6), record(7) + record(8), record(9, 0x80010000)))
write("rdt", "buffered", dgrams(b"".join(record(s, 0, (s, s, s, -s, -s, -s)) for s in range(100, 140))))
write("rdt", "extremes",
      dgrams(record(1, 0, (2**31 - 1, -2**31, 0, 2**31 - 1, -2**31, 1)), record(2, 0xFFFFFFFF),
             record(3), record(0x70000000), b"", bytes(2100)))
write("rdt", "request", struct.pack(">HHI", 0x1234, 2, 0))

# ---------------------------------------------------------------- samples_csv (identification)
SAMPLES_HEADER = "t,tau_x,tau_y,tau_z,f_x,f_y,f_z,b_px,b_py,b_pz,b_qx,b_qy,b_qz,b_qw\n"
write("samples_csv", "good",
      SAMPLES_HEADER + "".join(f"{0.02 * k},0.01,-0.02,0.03,{0.1 * k},-0.4,0.3,0.6,0.1,-0.05,0,0,0.0998,0.995\n"
                               for k in range(5)))
write("samples_csv", "crlf-comments",
      "# recorded by ftwire record\r\n" + SAMPLES_HEADER.replace("\n", "\r\n") +
      "0,0,0,0,0,0,0,0.5,0,0,0,0,0,1\r\n\r\n0.1,1e-3,2e-3,3e-3,-1,2,-3,0.5,0.01,0,0.7071068,0,0,0.7071068\r\n")
write("samples_csv", "errors",
      SAMPLES_HEADER + "0,0,0,0,0,0,0,0.5,0,0,0,0,0,1\n0.1,nan,0,0,0,0,0,0.5,0,0,0,0,0,1\n"
      "0.05,0,0,0,0,0,0,0.5,0,0,0,0,0,1\n0.2,0,0,0,0,0,0,0.5,0,0,0,0,0,2\n0.3,1,2\n")
write("samples_csv", "header-only", SAMPLES_HEADER)
write("samples_csv", "wrong-header", "t,a,b\n1,2,3\n")

# ---------------------------------------------------------------- recording_csv (shared/data layout)
REC_HEADER = "sample,tau_x,tau_y,tau_z,f_x,f_y,f_z," + ",".join(f"m{k}_x,m{k}_y,m{k}_z" for k in range(3)) + "\n"
write("recording_csv", "good",
      REC_HEADER + "".join(f"{k},-0.067,-0.141,-0.41,-3.38,-0.67,3.0,0,0,0,0.064,-0.02,-0.009,0.118,-0.067,-0.038\n"
                           for k in range(4)))
write("recording_csv", "missing-markers",
      REC_HEADER + "0,0,0,0,0,0,0,0,0,0,nan,nan,nan,0.1,0.2,0.3\n1,0,0,0,0,0,0,0,0,0,,,,0.1,0.2,0.3\n")
write("recording_csv", "torn-row", REC_HEADER + "0,0,0,0,0,0,0,0,0,0,0.1,0.1,0.1,0.2,0.2,0.2\n1,0,0,0,0.5")
write("recording_csv", "extra-columns",
      "sample,t,tau_x,tau_y,tau_z,f_x,f_y,f_z,b_px,m0_x,m0_y,m0_z,p0_x\n3,0.1,0,0,0,1,2,3,0.5,0,0,0,0\n")
write("recording_csv", "bad-numbers", REC_HEADER + "0,inf,0,0,0,0,0,0,0,0,1e999,0,0,0x10,0,0\n")

# ---------------------------------------------------------------- calibration (JSON files)
I6 = [[1.0 if i == j else 0.0 for j in range(6)] for i in range(6)]
LIN = {"format": "ftwire-calibration", "version": 1, "type": "linear", "frame": "wire",
       "units": "N·m, N (torque first)", "gain": I6, "offset": [0.01, 0, 0, -0.2, 0.1, 0],
       "residual_rms": [0.001] * 6, "samples": 100}
write("calibration", "linear", json.dumps(LIN))
QUAD = dict(LIN, type="quadratic", quadratic=[[0.001 * (i + j) for j in range(21)] for i in range(6)])
write("calibration", "quadratic", json.dumps(QUAD))
write("calibration", "errors-type", json.dumps(dict(LIN, type="cubic")))
write("calibration", "errors-shape", json.dumps(dict(LIN, gain=I6[:5])))
write("calibration", "not-json", "{\"format\": \"ftwire-calibration\", ")

# ---------------------------------------------------------------- scene (YAML files)
write("scene", "example", """name: example
obstacles:
  - name: post
    type: box
    size: [0.05, 0.05, 0.4]
    position: [0.4, 0.1, 0.0]
    rpy: [0, 0, 0]
  - {name: pole, type: cylinder, radius: 0.02, length: 0.5, position: [0.3, -0.1, 0]}
  - {name: ball, type: sphere, radius: 0.03, position: [0.5, 0, 0.2], quaternion: [0.7071068, 0, 0.7071068, 0]}
grippers:
  - {name: base_fingers, attach: base, type: box, size: [0.04, 0.06, 0.02], position: [-0.02, 0, 0]}
problem: {start: [0, 0, 0, 0, 0, 0]}
""")
write("scene", "errors", """name: bad
obstacles:
  - {name: cube, type: cube, size: [1, 1, 1]}
  - {name: neg, type: box, size: [-1, 1, 1], position: [0, 0]}
  - {name: typo, type: sphere, radius: 0.1, positon: [0, 0, 0]}
""")
write("scene", "half-size", "obstacles:\n  - {name: h, type: box, half_size: [0.1, 0.2, 0.3], position: [1, 2, 3]}\n")
for name in ("narrow_passage", "open"):  # the shipped scenes
    with open(os.path.join(HERE, "..", "..", "..", "deploy", "scenes", name + ".yaml")) as f:
        write("scene", name.replace("_", "-"), f.read())
