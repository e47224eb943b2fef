# SPDX-License-Identifier: MIT
# Yade's TesselationWrapper on strain_bench's packings: per-particle strain between the reference
# and the current snapshot CSVs (id,x,y,z,radius,... with '#' comments), for comparison with
# strain_bench (bench/README.md, "Per-particle strain vs bare CGAL Delaunay").
#
#   STRAIN_REF=ref.csv STRAIN_CUR=cur.csv yade -n -j1 -x bench/strain_yade.py
#
# Prints one line: N, the seconds spent loading (reading both CSVs and making the spheres),
# setState(0), setState(1) and computeDeformations (which triangulates: setState only copies the
# positions), and a check: the means of the diagonal per-particle deformation components over a
# sample of 2,000 particles (the homogeneous part of the motion is +0.01, +0.01, -0.02).
import os, sys, time

def read_csv(path):
    ids, pos, rad = [], [], []
    with open(path) as f:
        header = None
        for line in f:
            t = line.strip()
            if not t or t[0] == '#':
                continue
            fields = t.split(',')
            if header is None:
                header = {name: k for k, name in enumerate(fields)}
                ci, cx, cy, cz, cr = (header[c] for c in ('id', 'x', 'y', 'z', 'radius'))
                continue
            ids.append(int(fields[ci]))
            pos.append((float(fields[cx]), float(fields[cy]), float(fields[cz])))
            rad.append(float(fields[cr]))
    return ids, pos, rad

t0 = time.perf_counter()
ref_ids, ref_pos, ref_rad = read_csv(os.environ['STRAIN_REF'])
cur_ids, cur_pos, _ = read_csv(os.environ['STRAIN_CUR'])
# Dynamic spheres: MicroMacroAnalyser::makeState (behind setState) skips non-dynamic bodies.
O.bodies.append([sphere(p, r) for p, r in zip(ref_pos, ref_rad)])
body_of = {i: b for b, i in enumerate(ref_ids)}  # our id -> Yade body id (reference row)
current = [None] * len(ref_ids)
for i, p in zip(cur_ids, cur_pos):
    current[body_of[i]] = Vector3(*p)
t_load = time.perf_counter() - t0

TW = TesselationWrapper()
t0 = time.perf_counter()
TW.setState(0)
t_state0 = time.perf_counter() - t0
for b, p in zip(O.bodies, current):
    b.state.pos = p
t0 = time.perf_counter()
TW.setState(1)
t_state1 = time.perf_counter() - t0
t0 = time.perf_counter()
TW.computeDeformations()
t_def = time.perf_counter() - t0
n = len(ref_ids)
step = max(1, n // 2000)
sample = range(0, n, step)
# deformation(id, i, j) indexes Yade's Tenseur3, which counts from 1 (0 reads as zero).
diag = ['%.5f' % (sum(TW.deformation(b, k, k) for b in sample) / len(sample)) for k in (1, 2, 3)]
print('yade_tw N=%d load_s=%.3f setState0_s=%.3f setState1_s=%.3f computeDeformations_s=%.3f '
      'tessellation_deformation_s=%.3f mean_def_diagonal=%s' %
      (n, t_load, t_state0, t_state1, t_def, t_state0 + t_state1 + t_def, ','.join(diag)))
sys.stdout.flush()
os._exit(0)
