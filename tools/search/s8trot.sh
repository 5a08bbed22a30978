#!/bin/bash
# usage: s8trot.sh NAME DUR [--set k=v ...]   low band 0.3-0.6, high band 1.35-1.7 by 0.05, sigma 8
cd /work/search
name=$1; dur=$2; shift 2
for band in "0.3 0.6" "1.35 1.7"; do
  set -- "$@"
  b=($band)
  target/release/quadgait sweep --robot assets/robot-one-iteration.toml --sigma 8 --from-deg ${b[0]} --to-deg ${b[1]} --step-deg 0.05 --duration-s $dur --jobs 1 --quiet "$@" --out out/s6/$name/${b[0]} >/dev/null 2>&1
done
python3 - "$name" <<'PY'
import csv,sys,glob
name=sys.argv[1]
rows=[]
for f in sorted(glob.glob(f"/work/search/out/s6/{name}/*/sweep.csv")):
    rows+=list(csv.DictReader(open(f)))
lo=[r for r in rows if float(r['theta_deg'])<1]; hi=[r for r in rows if float(r['theta_deg'])>1]
def c(r,g): v=r[f'longest_{g}_cycles']; return int(v) if v else 0
def s(rs):
    return " ".join(f"{float(r['theta_deg']):.2f}:W{c(r,'walk')}/T{c(r,'trot')}/{float(r['frac_trot'])*100:.0f}%{'F' if r['fell']!='0' else ''}" for r in rs)
lw=sum(c(r,'walk')>=6 for r in lo); ht=sum(c(r,'trot')>=6 for r in hi)
print(f"{name}: low walk {lw}/{len(lo)} maxW {max(c(r,'walk') for r in lo)} lowT {max(c(r,'trot') for r in lo)} | high trot {ht}/{len(hi)} maxT {max(c(r,'trot') for r in hi)} meanfracT {sum(float(r['frac_trot']) for r in hi)/len(hi)*100:.0f}% hiW {max(c(r,'walk') for r in hi)}")
print("  ",s(lo)); print("  ",s(hi))
PY
