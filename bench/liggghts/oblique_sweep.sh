#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# oblique_sweep.sh [OUT.csv]
#
# What it does: runs LIGGGHTS 3.8 (Debian package 'liggghts', one process, no
# MPI) on the oblique impact of ONE glass sphere on a flat glass wall (the
# paper's glass bead), for a sweep of incidence angles, and writes the rebound
# velocities and spin as a CSV reference table for tests/numeric.
#
# The case (SI units):
#   sphere   R = 1.5e-3 m, rho = 2500 kg/m3, E = 70e9 Pa, nu = 0.22
#   wall     fix wall/gran ... primitive type 1 zplane 0.0 (same material, type 1)
#   contact  pair_style gran / fix wall/gran  model hertz tangential history
#            rolling_friction cdt; e = 0.7, mu = 0.5, mu_r = 0.01 (type pair 1-1);
#            hertz defaults otherwise (tangential damping on, limitForce off)
#   no gravity, no cohesion; fix nve/sphere; hard_particles yes (LIGGGHTS
#   refuses E > 1e9 Pa in SI units without it)
#   start    centre at z0 = R + 1e-7 m above the plane z = 0, velocity
#            (v sin(theta), 0, -v cos(theta)), v = 3.9 m/s, omega = 0
#   run      60 microseconds of simulated time (contact lasts ~8-14 us), then
#            vx, vz, omega_y of the sphere are read
#   sweep    dt = 1e-9 s for theta = 5, 10, ..., 85 deg (17 runs), then
#            dt = 1e-10 s for theta = 10, 30, 45, 60, 85 deg (convergence in dt)
#
# Inputs:
#   $1               optional output CSV path; default
#                    tests/numeric/data/liggghts_oblique_impact.csv under the
#                    repository root (its folder is created if needed)
#   LIGGGHTS=path    environment, optional: LIGGGHTS binary (default: liggghts on PATH)
#   KEEP=1           environment, optional: keep the temporary work folder
#                    (input scripts and log files of every run)
#
# Output: the CSV file, '#' comment lines (LIGGGHTS version, command, case),
# then the header
#   incidence_deg,dt_s,vx_out_m_s,vz_out_m_s,omega_y_out_rad_s
# and one row per run (17 rows at dt = 1e-9, then 5 rows at dt = 1e-10).
# The values are LIGGGHTS's own doubles printed with %.17g (thermo_modify
# format float), i.e. exact. omega_y > 0 for vx > 0 (friction acts in -x at
# the bottom contact point). Diagnostics (per-run e_n = vz_out/(v cos theta),
# Omega = 2 R omega_y / (mu (1+e) v cos theta), warnings, run time) go to stderr.
#
# Every run is checked (error otherwise): LIGGGHTS exits without ERROR, the
# sphere is no longer touching the wall at the end (z > R) and its velocity and
# spin did not change over the last 10 us of the run.
set -euo pipefail

usage() { echo "usage: $0 [OUT.csv]" >&2; exit 2; }
[[ $# -le 1 ]] || usage
[[ ${1:-} != -h && ${1:-} != --help ]] || usage

SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$SCRIPT_DIR/../.." && pwd)
OUT=${1:-$REPO/tests/numeric/data/liggghts_oblique_impact.csv}
LMP=${LIGGGHTS:-$(command -v liggghts || true)}
[[ -n $LMP && -x $LMP ]] || { echo "error: liggghts not found (apt-get install -y liggghts)" >&2; exit 2; }

# ---- the case
RADIUS=1.5e-3
DENSITY=2500
YOUNG=70.0e9
POISSON=0.22
REST=0.7
MU=0.5
MUR=0.01
SPEED=3.9
GAP=1.0e-7
T_END=60.0e-6          # simulated time per run (s)
N_CHECK=6              # thermo output every T_END/N_CHECK; last two must agree
ANGLES_COARSE="5 10 15 20 25 30 35 40 45 50 55 60 65 70 75 80 85"
DT_COARSE=1e-9
ANGLES_FINE="10 30 45 60 85"
DT_FINE=1e-10

WORK=$(mktemp -d "${TMPDIR:-/tmp}/liggghts_oblique.XXXXXX")
if [[ ${KEEP:-0} == 1 ]]; then
    echo "work folder kept: $WORK" >&2
else
    trap 'rm -rf "$WORK"' EXIT
fi

# One LIGGGHTS run. Arguments: THETA_DEG DT. Appends one CSV row to $WORK/rows.csv.
run_one() {
    local theta=$1 dt=$2 tag steps every vx0 vz0 z0 box
    tag="t${theta}_dt${dt}"
    # steps = T_END/dt, thermo interval, initial state; %.17g = full double precision
    read -r steps every vx0 vz0 z0 box < <(awk -v th="$theta" -v dt="$dt" -v te="$T_END" \
        -v nc="$N_CHECK" -v v="$SPEED" -v r="$RADIUS" -v gap="$GAP" 'BEGIN{
        pi = atan2(0, -1); a = th * pi / 180
        n = int(te / dt + 0.5); ev = int(n / nc); if (ev < 1) ev = 1
        # box: x from -4R to 4R + travel, y +-4R, z from -R to z0 + 4R + travel
        travel = v * te
        printf "%d %d %.17g %.17g %.17g %.17g\n", n, ev, v * sin(a), -v * cos(a), r + gap, 4 * r + travel }')

    cat > "$WORK/in.$tag" <<EOF
# bench/liggghts/oblique_sweep.sh: one glass sphere on a glass plane, theta = $theta deg, dt = $dt s
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
region          domain block -$box $box -$box $box -$RADIUS $box units box
create_box      1 domain

neighbor        3.0e-4 bin
neigh_modify    delay 0 every 1 check yes

# E > 1 GPa is refused in SI units unless hard_particles is set
hard_particles  yes
fix m1 all property/global youngsModulus peratomtype $YOUNG
fix m2 all property/global poissonsRatio peratomtype $POISSON
fix m3 all property/global coefficientRestitution peratomtypepair 1 $REST
fix m4 all property/global coefficientFriction peratomtypepair 1 $MU
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 $MUR

pair_style      gran model hertz tangential history rolling_friction cdt
pair_coeff      * *
timestep        $dt

# wall material = type 1 (glass): glass-wall uses the glass-glass values
fix wall   all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane 0.0

create_atoms    1 single 0.0 0.0 $z0 units box
set             atom 1 diameter $(awk -v r="$RADIUS" 'BEGIN{printf "%.17g", 2 * r}') density $DENSITY
velocity        all set $vx0 0.0 $vz0 units box
fix integr all nve/sphere

compute         spin all property/atom omegay
variable        zo  equal z[1]
variable        vxo equal vx[1]
variable        vzo equal vz[1]
variable        wyo equal c_spin[1]
thermo_style    custom step atoms v_zo v_vxo v_vzo v_wyo
thermo_modify   lost error norm no format float %.17g
thermo          $every
run             $steps
EOF
    local rc=0
    ( cd "$WORK" && OMP_NUM_THREADS=1 "$LMP" -in "in.$tag" -log "log.$tag" -screen none -nocite ) \
        > "$WORK/stdout.$tag" 2>&1 || rc=$?
    local log=$WORK/log.$tag
    if [[ $rc -ne 0 ]] || grep -q "^ERROR" "$log" 2>/dev/null; then
        echo "error: liggghts failed for theta=$theta dt=$dt (rc=$rc); last lines:" >&2
        tail -n 20 "$log" "$WORK/stdout.$tag" >&2 2>/dev/null || true
        exit 1
    fi
    grep -h "WARNING" "$log" "$WORK/stdout.$tag" 2>/dev/null | sort -u | sed "s/^/liggghts ($tag): /" >&2 || true
    # thermo block of the run: 'step atoms z vx vz wy' lines; check + take the last
    awk -v steps="$steps" -v r="$RADIUS" -v th="$theta" -v dt="$dt" -v rows="$WORK/rows.csv" '
        /^ *Step +Atoms +(v_)?zo / { h = 1; next }
        /^Loop time/ { h = 0 }
        h && $1 ~ /^[0-9]+$/ && NF == 6 { n++; prev = cur; cur = $0; last = $1 }
        END {
            if (n < 2 || last != steps) { printf "error: theta=%s dt=%s: thermo output incomplete\n", th, dt > "/dev/stderr"; exit 1 }
            split(prev, p, " "); split(cur, c, " ")
            if (c[2] != 1) { printf "error: theta=%s dt=%s: %s atoms at the end\n", th, dt, c[2] > "/dev/stderr"; exit 1 }
            if (!(c[3] > r + 0)) { printf "error: theta=%s dt=%s: sphere still touches the wall at the end (z=%s)\n", th, dt, c[3] > "/dev/stderr"; exit 1 }
            if (p[4] != c[4] || p[5] != c[5] || p[6] != c[6]) {
                printf "error: theta=%s dt=%s: velocity/spin still changing at the end of the run\n", th, dt > "/dev/stderr"; exit 1 }
            printf "%s,%s,%s,%s,%s\n", th, dt, c[4], c[5], c[6] >> rows
        }' "$log"
}

T0=$(date +%s.%N)
: > "$WORK/rows.csv"
for th in $ANGLES_COARSE; do run_one "$th" "$DT_COARSE"; done
for th in $ANGLES_FINE;   do run_one "$th" "$DT_FINE";   done
T1=$(date +%s.%N)

VERSION=$(head -n 1 "$WORK/log.t${ANGLES_COARSE%% *}_dt$DT_COARSE")
CMD="bench/liggghts/oblique_sweep.sh"
[[ $# -ge 1 ]] && CMD="$CMD $(printf '%q' "$1")"

mkdir -p "$(dirname "$OUT")"
{
    echo "# $VERSION"
    echo "# made by: $CMD"
    echo "# case: one sphere on the plane z=0 (fix wall/gran primitive zplane, same material type 1), R=$RADIUS m, rho=$DENSITY kg/m3, E=$YOUNG Pa, nu=$POISSON, hertz + tangential history (damping on) + rolling_friction cdt, e=$REST, mu=$MU, mu_r=$MUR, no gravity, v=$SPEED m/s at incidence theta from the normal, z0=R+$GAP m, omega0=0, fix nve/sphere, values after ${T_END} s"
    echo "incidence_deg,dt_s,vx_out_m_s,vz_out_m_s,omega_y_out_rad_s"
    cat "$WORK/rows.csv"
} > "$OUT"

# diagnostics (stderr, no assertions): normal restitution and normalised spin
awk -F',' -v v="$SPEED" -v r="$RADIUS" -v mu="$MU" -v e="$REST" 'BEGIN{
    pi = atan2(0, -1); printf "%6s %6s %14s %14s\n", "theta", "dt", "vz/(v cos)", "Omega" > "/dev/stderr" }
    { vn = v * cos($1 * pi / 180)
      printf "%6s %6s %14.8f %14.8f\n", $1, $2, $4 / vn, 2 * r * $5 / (mu * (1 + e) * vn) > "/dev/stderr" }' "$WORK/rows.csv"
awk -v a="$T0" -v b="$T1" -v out="$OUT" -v n="$(wc -l < "$WORK/rows.csv")" 'BEGIN{ printf "wrote %s (%d LIGGGHTS runs in %.1f s)\n", out, n, b - a > "/dev/stderr" }'
