#!/usr/bin/env bash
# run_liggghts.sh PACKING.csv CYLINDER_RADIUS_M [STEPS]
#
# Runs LIGGGHTS 3.8 (Debian package 'liggghts') on one core on exactly the
# particle packing given in our snapshot CSV format, with the glass-bead
# contact model, a floor at z = 0 and a vertical cylinder wall of radius
# CYLINDER_RADIUS_M around the z axis. After a short warm-up run it does a
# timed run of STEPS steps (default 2000) and prints ONE line on stdout:
#
#   liggghts N=<atoms> steps=<steps> seconds=<loop time> particle_steps_per_second=<value>
#
# taken from LIGGGHTS's own "Loop time of X on 1 procs for S steps with N atoms"
# line of the timed run. Everything else goes to stderr.
#
# CSV: optional '#' comment lines, then a header row containing at least
# id,x,y,z,radius (SI units, metres; other columns are ignored), then one row
# per particle. Particles are renumbered 1..N in file order, start at rest.
#
# Environment (all optional):
#   WARMUP=200        warm-up steps before the timed run
#   KEEP=1            keep the temporary work folder (data file, input, log)
#   LIGGGHTS=path     LIGGGHTS binary (default: liggghts on PATH)
#   SKIN_FRAC=0.1     neighbour skin as a fraction of the largest diameter
#   BIN_FRAC=1.0      bin size as a fraction of the neighbour cutoff
#                     (cutoff = largest diameter + skin)
set -euo pipefail

usage() { echo "usage: $0 PACKING.csv CYLINDER_RADIUS_M [STEPS]" >&2; exit 2; }
[[ $# -ge 2 && $# -le 3 ]] || usage
PACKING=$1
RCYL=$2
STEPS=${3:-2000}
WARMUP=${WARMUP:-200}
SKIN_FRAC=${SKIN_FRAC:-0.1}
BIN_FRAC=${BIN_FRAC:-1.0}
LMP=${LIGGGHTS:-$(command -v liggghts || true)}

[[ -r $PACKING ]] || { echo "error: cannot read $PACKING" >&2; exit 2; }
[[ -n $LMP && -x $LMP ]] || { echo "error: liggghts not found (apt-get install -y liggghts)" >&2; exit 2; }
[[ $STEPS =~ ^[0-9]+$ && $STEPS -gt 0 ]] || { echo "error: STEPS must be a positive integer" >&2; exit 2; }
[[ $WARMUP =~ ^[0-9]+$ ]] || { echo "error: WARMUP must be a non-negative integer" >&2; exit 2; }
awk -v r="$RCYL" 'BEGIN{ exit !(r ~ /^[0-9.eE+-]+$/ && r+0 > 0) }' \
    || { echo "error: CYLINDER_RADIUS_M must be a positive number" >&2; exit 2; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/liggghts_bench.XXXXXX")
if [[ ${KEEP:-0} == 1 ]]; then
    echo "work folder kept: $WORK" >&2
else
    trap 'rm -rf "$WORK"' EXIT
fi

# ---------------------------------------------------------------------------
# 1. CSV -> LIGGGHTS data file (atom_style granular: id type diameter density x y z)
#    Positions are copied verbatim (no re-rounding); diameter = 2*radius printed
#    with %.17g, i.e. full double precision.
# ---------------------------------------------------------------------------
DENSITY=2500
awk -F',' -v out="$WORK/atoms.txt" -v meta="$WORK/meta.txt" -v rho="$DENSITY" -v R="$RCYL" '
function trim(s) { gsub(/^[ \t"]+|[ \t"\r]+$/, "", s); return s }
function isnum(s) { return s ~ /^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$/ }
/^[ \t]*#/ || /^[ \t\r]*$/ { next }
!have_header {
    for (i = 1; i <= NF; i++) col[tolower(trim($i))] = i
    split("id x y z radius", need, " ")
    for (k = 1; k <= 5; k++) if (!(need[k] in col)) {
        printf "error: CSV header lacks column \"%s\"\n", need[k] > "/dev/stderr"; bad = 1; exit 1 }
    cx = col["x"]; cy = col["y"]; cz = col["z"]; cr = col["radius"]
    have_header = 1; next
}
{
    x = trim($cx); y = trim($cy); z = trim($cz); r = trim($cr)
    if (!isnum(x) || !isnum(y) || !isnum(z) || !isnum(r) || r + 0 <= 0) {
        printf "error: bad particle row %d: %s\n", NR, $0 > "/dev/stderr"; bad = 1; exit 1 }
    n++
    printf "%d 1 %.17g %d %s %s %s\n", n, 2 * r, rho, x, y, z > out
    if (n == 1) { zmin = z - r; zmax = z + r; rmax = rmin = r + 0 }
    if (z - r < zmin) zmin = z - r; if (z + r > zmax) zmax = z + r
    if (r + 0 > rmax) rmax = r + 0; if (r + 0 < rmin) rmin = r + 0
    rad = sqrt(x * x + y * y) + r; if (rad > radout) radout = rad
    ax = (x < 0 ? -x : x + 0); ay = (y < 0 ? -y : y + 0)
    if (ax > xyext) xyext = ax; if (ay > xyext) xyext = ay
    vol += 4.18879020478639098 * r * r * r
}
END {
    if (bad) exit 1
    if (n == 0) { print "error: no particles in CSV" > "/dev/stderr"; exit 1 }
    printf "N=%d\nRMAX=%.17g\nRMIN=%.17g\nZTOP=%.17g\nZBOT=%.17g\nRADOUT=%.17g\nXYEXT=%.17g\nVOL=%.17g\n",
        n, rmax, rmin, zmax, zmin, radout, xyext, vol > meta
}' "$PACKING"
# shellcheck disable=SC1091
source "$WORK/meta.txt"

# geometry checks (warnings only: LIGGGHTS would just push the particles out)
awk -v zb="$ZBOT" -v ro="$RADOUT" -v R="$RCYL" -v rmin="$RMIN" 'BEGIN{
    if (zb < -0.01 * rmin) printf "warning: a particle penetrates the floor z=0 by %.3g m\n", -zb > "/dev/stderr"
    if (ro > R + 0.01 * rmin) printf "warning: a particle sticks out of the cylinder r=%s by %.3g m\n", R, ro - R > "/dev/stderr"
}'

# Box (non-periodic, f f f): encloses the cylinder and the packing, floor z=0
# inside the box, headroom of max(0.25*height, 10 diameters) above the top.
read -r XLO XHI ZLO ZHI SKIN BIN DMAX < <(awk -v R="$RCYL" -v xy="$XYEXT" -v rmax="$RMAX" \
    -v zt="$ZTOP" -v zb="$ZBOT" -v sf="$SKIN_FRAC" -v bf="$BIN_FRAC" 'BEGIN{
    d = 2 * rmax; ext = (R > xy + rmax ? R : xy + rmax) + d
    zlo = (zb < 0 ? zb : 0) - d
    h = zt; head = (0.25 * h > 10 * d ? 0.25 * h : 10 * d)
    skin = sf * d; bin = bf * (d + skin)
    printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", -ext, ext, zlo, zt + head, skin, bin, d }')

{
    echo "LIGGGHTS data file written by bench/liggghts/run_liggghts.sh from $(basename "$PACKING")"
    echo
    echo "$N atoms"
    echo "1 atom types"
    echo
    echo "$XLO $XHI xlo xhi"
    echo "$XLO $XHI ylo yhi"
    echo "$ZLO $ZHI zlo zhi"
    echo
    echo "Atoms"
    echo
    cat "$WORK/atoms.txt"
} > "$WORK/data.packing"
rm -f "$WORK/atoms.txt"

# ---------------------------------------------------------------------------
# 2. Input script (+ a helper that records the CPU time LIGGGHTS has used, so
#    that the CPU time of the timed run can be compared with its wall time)
# ---------------------------------------------------------------------------
cat > "$WORK/cpu.sh" <<'CPUEOF'
#!/bin/sh
# write utime+stime (s) of the nearest ancestor process named liggghts to $1
p=$PPID
while [ "$p" -gt 1 ]; do
  if [ "$(cat /proc/$p/comm 2>/dev/null)" = liggghts ]; then
    awk -v tck="$(getconf CLK_TCK)" '{ sub(/^.*\) /, ""); printf "%.2f\n", ($12 + $13) / tck }' /proc/$p/stat > "$1"
    exit 0
  fi
  p=$(awk '{ sub(/^.*\) /, ""); print $2 }' /proc/$p/stat 2>/dev/null || echo 1)
done
echo NA > "$1"
CPUEOF

cat > "$WORK/in.bench" <<EOF
# bench/liggghts/run_liggghts.sh: glass beads, Hertz + history + CDT rolling friction
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
read_data       data.packing

neighbor        $SKIN bin
neigh_modify    delay 0 every 1 check yes binsize $BIN

# E > 1 GPa is refused in SI units unless hard_particles is set
hard_particles  yes
fix m1 all property/global youngsModulus peratomtype 70.0e9
fix m2 all property/global poissonsRatio peratomtype 0.22
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.7
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.01

pair_style      gran model hertz tangential history rolling_friction cdt
pair_coeff      * *
timestep        3.0e-7

fix gravi  all gravity 9.81 vector 0.0 0.0 -1.0
# walls are material type 1 (glass) -> same glass-glass coefficients
fix floor  all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane 0.0
fix cyl    all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zcylinder $RCYL 0.0 0.0
fix integr all nve/sphere

# ---- warm-up (also reports dt as a fraction of the Rayleigh and Hertz times)
fix ts all check/timestep/gran $(( WARMUP > 0 ? WARMUP : 1 )) 1.0 1.0
thermo_style    custom step atoms ke f_ts[1] f_ts[2]
thermo_modify   lost error norm no
thermo          $(( WARMUP > 0 ? WARMUP : 1 ))
run             $WARMUP
unfix ts

# ---- timed run
thermo_style    custom step atoms ke
thermo_modify   lost error norm no
thermo          $STEPS
shell           sh cpu.sh cpu_before.txt
run             $STEPS
shell           sh cpu.sh cpu_after.txt
EOF

# ---------------------------------------------------------------------------
# 3. Run (single process, no mpirun) and parse LIGGGHTS's own timing line
# ---------------------------------------------------------------------------
echo "load average before the run: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null) ($(nproc 2>/dev/null) cores)" >&2
echo "running LIGGGHTS: N=$N warmup=$WARMUP steps=$STEPS skin=$SKIN binsize=$BIN box z=[$ZLO,$ZHI]" >&2
set +e
( cd "$WORK" && OMP_NUM_THREADS=1 "$LMP" -in in.bench -log log.liggghts -screen none -nocite ) \
    > "$WORK/stdout.txt" 2>&1
rc=$?
set -e
LOG=$WORK/log.liggghts
if [[ $rc -ne 0 ]] || grep -q "^ERROR" "$LOG" 2>/dev/null; then
    echo "error: liggghts failed (rc=$rc); last lines of the log:" >&2
    tail -n 20 "$LOG" "$WORK/stdout.txt" >&2 2>/dev/null || true
    [[ ${KEEP:-0} == 1 ]] || echo "(rerun with KEEP=1 to keep $WORK)" >&2
    exit 1
fi

# diagnostics to stderr: Rayleigh/Hertz fractions from the warm-up, neighbour stats
awk '/f_ts\[1\]/{h=1; next} h && NF>=5 && $1 ~ /^[0-9]+$/ {ray=$4; hz=$5} /^Loop time/{h=0}
     END{ if (ray != "") printf "dt/rayleigh=%s dt/hertz=%s (warm-up)\n", ray, hz > "/dev/stderr" }' "$LOG"
awk '/^Loop time of/{blk=""} {blk = blk $0 "\n"} END{printf "%s", blk}' "$LOG" \
    | grep -E "^(Pair|Neigh|Comm|Modify|Outpt|Other) +time|^Ave neighs/atom|^Neighbor list builds|^Dangerous builds" \
    | sed 's/^/  timed run: /' >&2 || true

LOOP=$(grep -E "^Loop time of .* on 1 procs for $STEPS steps with" "$LOG" | tail -n 1 || true)
if [[ -z $LOOP ]]; then
    echo "error: no 'Loop time of ... on 1 procs for $STEPS steps' line in the LIGGGHTS log" >&2
    exit 1
fi
NLOOP=$(echo "$LOOP" | sed -n 's/.* steps with \([0-9]*\) atoms.*/\1/p')
[[ $NLOOP == "$N" ]] || echo "warning: $N particles in the CSV but $NLOOP atoms at the end of the timed run" >&2

# contention indicator: CPU time used by LIGGGHTS during the timed run / its loop (wall) time
CPU0=$(cat "$WORK/cpu_before.txt" 2>/dev/null || echo NA)
CPU1=$(cat "$WORK/cpu_after.txt" 2>/dev/null || echo NA)
echo "$LOOP" | awk -v c0="$CPU0" -v c1="$CPU1" '{
    if (c0 == "NA" || c1 == "NA" || c0 == "" || c1 == "") exit
    split($0, w, " "); wall = w[4]
    if (wall >= 0.5) printf "timed run: cpu %.2f s / loop %.3f s = cpu/wall %.2f%s\n", c1 - c0, wall, (c1 - c0) / wall,
        ((c1 - c0) / wall < 0.9 ? "  <-- run was probably disturbed by other load" : "") > "/dev/stderr" }'
echo "$LOOP" | awk '{
    if (match($0, /Loop time of [^ ]+ on [0-9]+ procs for [0-9]+ steps with [0-9]+ atoms/) == 0) exit 1
    split(substr($0, RSTART, RLENGTH), w, " ")
    secs = w[4]; steps = w[9]; n = w[12]
    printf "liggghts N=%d steps=%d seconds=%s particle_steps_per_second=%.0f\n", n, steps, secs, n * steps / secs
}'
