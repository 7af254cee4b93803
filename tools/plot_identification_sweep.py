#!/usr/bin/python3
# The figure and table of docs/accuracy.md, "Identification": a sweep of
# scenarios/sweeps/identification_thrust_wake.toml (iceload sweep ... -o DIR) read back from
# DIR/summary.csv. Usage: /usr/bin/python3 tools/plot_identification_sweep.py DIR FIGURE.png
# (needs Debian's python3-numpy and python3-matplotlib; prints the markdown table).
import csv, sys, numpy as np
rows=list(csv.DictReader(open(sys.argv[1]+"/summary.csv")))
tab={}
for r in rows:
    k=(float(r["truth.propulsion.thrust_deduction"]),float(r["truth.propulsion.wake_fraction"]))
    tab.setdefault(k,{})[r["estimator.identify"]]=r
print("| truth t | truth w | told: mean surge error | identified | NEES of 100 s means (told / identified) | 0.2 Hz corr X (told / identified) |")
print("|---|---|---|---|---|---|")
e_t=[];e_i=[];n_t=[];n_i=[]
for k,v in sorted(tab.items()):
    a=v["none"]; b=v["open-water"]
    f=lambda r,c: float(r[c])
    e_t.append(100*f(a,"dofs.X.mean_rel_error")); e_i.append(100*f(b,"dofs.X.mean_rel_error"))
    n_t.append(f(a,"dofs.X.consistency.nees_of_means")); n_i.append(f(b,"dofs.X.consistency.nees_of_means"))
    print(f"| {k[0]:g} | {k[1]:g} | {e_t[-1]:+.1f} % | {e_i[-1]:+.1f} % | {n_t[-1]:.2f} / {n_i[-1]:.2f} | {f(a,'dofs.X.bands.0.2.corr'):.3f} / {f(b,'dofs.X.bands.0.2.corr'):.3f} |")
print(f"max |err| told {max(map(abs,e_t)):.1f}  ident {max(map(abs,e_i)):.1f}; rms told {np.sqrt(np.mean(np.square(e_t))):.1f} ident {np.sqrt(np.mean(np.square(e_i))):.1f}; mean NEES told {np.mean(n_t):.2f} ident {np.mean(n_i):.2f}")
# figure
import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt
ts=sorted(set(k[0] for k in tab)); ws=sorted(set(k[1] for k in tab))
fig,ax=plt.subplots(1,2,figsize=(10,4),sharey=True)
for j,(lab,arr) in enumerate([("told model",e_t),("identified from open water",e_i)]):
    i=0
    for ti,t in enumerate(ts):
        ys=[arr[ti*len(ws)+wi] for wi in range(len(ws))]
        ax[j].plot(ws,ys,"o-",label=f"truth t = {t:g}")
    ax[j].axhspan(-5,5,color="0.9"); ax[j].axhline(0,color="k",lw=0.5)
    ax[j].set_title(lab); ax[j].set_xlabel("truth's wake fraction w"); ax[j].grid(alpha=0.3)
ax[0].set_ylabel("mean surge ice-load error, %"); ax[0].legend()
fig.suptitle("oden_transit_short, aided (causal): the truth's propeller–hull interaction against the told model")
fig.tight_layout(); fig.savefig(sys.argv[2],dpi=90)
