#!/usr/bin/python3
"""Make a settled test packing (our snapshot CSV format) with LIGGGHTS.

1. Random sequential placement (no overlaps) of N spheres in a tall cylinder
   at a low solid fraction (default 0.30), done here in Python/numpy.
2. LIGGGHTS pours them under gravity onto the floor (z = 0) inside the
   cylinder wall, with the same glass-bead contact model as run_liggghts.sh,
   and runs in chunks until the packing is at rest (max speed below a
   threshold) or a step limit is hit.
3. The final positions are dumped with 17 significant digits and written as
   CSV:  '# ...' comment lines, then 'id,x,y,z,radius' (SI units, metres).

Usage (use the system python, it has numpy):
    /usr/bin/python3 make_test_packing.py --n 2000 --out packing_2000.csv
    /usr/bin/python3 make_test_packing.py --n 5000 --out packing_5000.csv

Needs the Debian package 'liggghts' (binary /usr/bin/liggghts).
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def random_sequential_placement(n, radii, cyl_r, phi, rng, z0):
    """Place n non-overlapping spheres in a cylinder, loose (solid fraction phi)."""
    rmax = float(radii.max())
    gap = 0.02 * rmax                       # keep clear of the walls / each other
    r_eff = cyl_r - rmax - gap              # allowed radius for centres
    if r_eff <= 0:
        sys.exit("cylinder too small for the particles")
    vol = float(np.sum(4.0 / 3.0 * math.pi * radii ** 3))
    height = vol / (phi * math.pi * cyl_r ** 2)
    zlo = z0 + rmax + gap
    zhi = zlo + height
    cell = 2.0 * rmax + gap
    grid = {}
    pos = np.empty((n, 3))
    # place big ones first (helps if radii are spread)
    order = np.argsort(-radii)
    for k, i in enumerate(order):
        ri = radii[i]
        for attempt in range(200000):
            # uniform in the disc
            rr = r_eff * math.sqrt(rng.random())
            th = 2.0 * math.pi * rng.random()
            p = (rr * math.cos(th), rr * math.sin(th), zlo + (zhi - zlo) * rng.random())
            c = (int(math.floor(p[0] / cell)), int(math.floor(p[1] / cell)),
                 int(math.floor(p[2] / cell)))
            ok = True
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for j in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                            q = pos[j]
                            lim = ri + radii[j] + gap
                            if ((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2
                                    + (p[2] - q[2]) ** 2) < lim * lim:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                pos[i] = p
                grid.setdefault(c, []).append(i)
                break
        else:
            sys.exit("random placement failed; lower --phi-init")
    return pos, zhi + rmax


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=2000, help="number of beads (2000)")
    ap.add_argument("--diameter", type=float, default=0.003, help="bead diameter, m (0.003)")
    ap.add_argument("--size-spread", type=float, default=0.0,
                    help="relative uniform spread of the diameter, e.g. 0.05 = +-5%% (0)")
    ap.add_argument("--cyl-radius", type=float, default=0.019, help="cylinder radius, m (0.019)")
    ap.add_argument("--phi-init", type=float, default=0.30, help="initial loose solid fraction (0.30)")
    ap.add_argument("--v0", type=float, default=0.5,
                    help="initial downward speed, m/s, to shorten the pour (0.5)")
    ap.add_argument("--dt", type=float, default=3.0e-7, help="time step, s (3e-7)")
    ap.add_argument("--chunk", type=int, default=20000, help="steps between rest checks (20000)")
    ap.add_argument("--max-steps", type=int, default=2000000, help="step limit (2e6)")
    ap.add_argument("--vrest", type=float, default=2.0e-3,
                    help="packing counts as settled when max speed < vrest, m/s (2e-3)")
    ap.add_argument("--seed", type=int, default=12345)
    ap.add_argument("--out", required=True, help="output CSV")
    ap.add_argument("--keep", action="store_true", help="keep the LIGGGHTS work folder")
    args = ap.parse_args()

    liggghts = shutil.which("liggghts")
    if not liggghts:
        sys.exit("liggghts not found (apt-get install -y liggghts)")

    rng = np.random.default_rng(args.seed)
    n = args.n
    d = args.diameter * (1.0 + args.size_spread * (2.0 * rng.random(n) - 1.0))
    radii = 0.5 * d
    pos, ztop = random_sequential_placement(n, radii, args.cyl_radius, args.phi_init, rng, 0.0)

    work = tempfile.mkdtemp(prefix="liggghts_pour_")
    rho = 2500.0
    R = args.cyl_radius
    margin = 2.0 * float(radii.max())
    with open(os.path.join(work, "data.pour"), "w") as f:
        f.write("LIGGGHTS data file: loose random placement for make_test_packing.py\n\n")
        f.write("%d atoms\n1 atom types\n\n" % n)
        f.write("%.17g %.17g xlo xhi\n" % (-R - margin, R + margin))
        f.write("%.17g %.17g ylo yhi\n" % (-R - margin, R + margin))
        f.write("%.17g %.17g zlo zhi\n\n" % (-margin, ztop + 10 * margin))
        f.write("Atoms\n\n")
        for i in range(n):
            f.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n"
                    % (i + 1, d[i], rho, pos[i, 0], pos[i, 1], pos[i, 2]))
        f.write("\nVelocities\n\n")
        for i in range(n):   # vx vy vz wx wy wz
            f.write("%d 0 0 %.17g 0 0 0\n" % (i + 1, -args.v0))

    script = """# make_test_packing.py: pour of glass beads (same model as run_liggghts.sh)
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
read_data       data.pour
neighbor        {skin:.17g} bin
neigh_modify    delay 0
hard_particles  yes
fix m1 all property/global youngsModulus peratomtype 70.0e9
fix m2 all property/global poissonsRatio peratomtype 0.22
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.7
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.01
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
timestep {dt:.17g}
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane 0.0
fix cyl   all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zcylinder {R:.17g} 0.0 0.0
fix integr all nve/sphere
variable vmag atom sqrt(vx*vx+vy*vy+vz*vz)
compute vmax all reduce max v_vmag
compute ztop all reduce max z
variable vmax equal c_vmax
thermo_style custom step atoms ke c_vmax c_ztop
thermo_modify norm no lost error
thermo {chunk}
variable it loop {nchunks}
label loop
run {chunk}
if "${{vmax}} < {vrest:.17g}" then "jump SELF settled"
next it
jump SELF loop
variable st equal step
print "POUR_LIMIT vmax=${{vmax}} step=${{st}}"
jump SELF write
label settled
variable st equal step
print "POUR_DONE vmax=${{vmax}} step=${{st}}"
label write
dump out all custom 1 final.dump id x y z radius
dump_modify out format "%d %.17g %.17g %.17g %.17g" sort id
run 0
""".format(skin=0.1 * float(d.max()), dt=args.dt, R=R, chunk=args.chunk,
           nchunks=max(1, args.max_steps // args.chunk), vrest=args.vrest)
    with open(os.path.join(work, "in.pour"), "w") as f:
        f.write(script)

    print("pour: N=%d, initial column top z=%.4f m, work dir %s" % (n, ztop, work), flush=True)
    t0 = time.time()
    with open(os.path.join(work, "screen.txt"), "w") as scr:
        rc = subprocess.call([liggghts, "-in", "in.pour", "-log", "log.pour", "-nocite"],
                             cwd=work, stdout=scr, stderr=subprocess.STDOUT)
    wall = time.time() - t0
    screen = open(os.path.join(work, "screen.txt")).read()
    if rc != 0 or not os.path.exists(os.path.join(work, "final.dump")):
        sys.stdout.write(screen[-3000:])
        sys.exit("LIGGGHTS pour failed (rc=%d), see %s" % (rc, work))
    m = re.search(r"POUR_(DONE|LIMIT) vmax=(\S+) step=(\S+)", screen)
    settled = m is not None and m.group(1) == "DONE"
    if not settled:
        print("WARNING: step limit reached before the packing came to rest", file=sys.stderr)

    # parse the dump (last snapshot)
    lines = open(os.path.join(work, "final.dump")).read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    rows = [l.split() for l in lines[start + 1:] if l.strip()]
    if len(rows) != n:
        print("WARNING: %d atoms in the dump, %d were placed" % (len(rows), n), file=sys.stderr)
    with open(args.out, "w") as f:
        f.write("# settled test packing made by bench/liggghts/make_test_packing.py (LIGGGHTS %s)\n"
                % "3.8")
        f.write("# N=%d diameter=%g size_spread=%g cylinder_radius=%.17g seed=%d "
                "settled=%s steps=%s vmax=%s\n"
                % (len(rows), args.diameter, args.size_spread, R, args.seed,
                   "yes" if settled else "no", m.group(3) if m else "?",
                   m.group(2) if m else "?"))
        f.write("# glass: E=70e9 nu=0.22 rho=2500 e=0.7 mu=0.5 mu_r=0.01 dt=%g g=9.81\n" % args.dt)
        f.write("id,x,y,z,radius\n")
        for r in rows:
            f.write("%s,%s,%s,%s,%s\n" % (r[0], r[1], r[2], r[3], r[4]))
    z = np.array([float(r[3]) for r in rows])
    print("wrote %s: N=%d, settled=%s, steps=%s, max z=%.5f m, wall time %.0f s"
          % (args.out, len(rows), "yes" if settled else "no", m.group(3) if m else "?",
             z.max(), wall))
    if not args.keep:
        shutil.rmtree(work)
    else:
        print("kept work dir", work)


if __name__ == "__main__":
    main()
