#!/usr/bin/env python3
"""A numpy prototype of a second-order ("gated") forward model against the paper's net, trained and
tested the way `situated experiment retrain --recipe improved` does, on recorded sequences.

The paper's net (eq. 2) takes x_n as one more input unit. The gated net (the higher-order net
the paper's section 7 points at) has one first-layer matrix per decision and blends them by
x_n: a = (1 - x_n) (W0 [p_n; c_n; 1]) + x_n (W1 [p_n; c_n; 1]); the rest is eq. (2). With binary
x it is a transition table over the hidden state; with x in [0, 1] it stays differentiable in x
(what the planner needs). Training: windows of 10 open-loop steps from a random context and 7
closed-loop steps, every 2 samples, J of eq. (3) plus weight decay, the gradient clipped to norm
1, Adam 0.01, 20,000 iterations (the improved recipe of docs/LEARNING.md). Test: from a random
context in open loop until every unit is within 0.15 twice in succession (at most 40 steps), then
7 lookahead steps in closed loop under the decisions the robot took; 50 travels after the first
193 events, one after another. Prototype only (about 50 s per model): the services use the C++
kernel of common/rnn, which has no gated net.

Usage: /usr/bin/python3 tools/analysis/gated_rnn_prototype.py DIR [--gated] [--hidden 20]
       [--context 6] [--iterations 20000] [--weight-decay 0.03] [--sequences 10] [--samples 193]
       /usr/bin/python3 tools/analysis/gated_rnn_prototype.py --check-gradient
"""
import argparse
import glob
import json
import os
import sys
import time

import numpy as np


def sig(z): return 1/(1+np.exp(-z))
class Net:
    def __init__(s,P,C,H,gated,rng,scale=0.1):
        s.P,s.C,s.H,s.g=P,C,H,gated
        nin=P+C+(0 if gated else 1)
        s.W=[rng.uniform(-scale,scale,(H,nin+1)) for _ in range(2 if gated else 1)]
        s.V=rng.uniform(-scale,scale,(P+C,H+1))
    def params(s): return s.W+[s.V]
    def pre(s,u,x):  # u: (nin', B) with ones row appended inside
        B=u.shape[1]; ua=np.vstack([u,np.ones((1,B))])
        if s.g: return (1-x)*(s.W[0]@ua)+x*(s.W[1]@ua), ua
        ua=np.vstack([u[:s.P],x[None,:] if x.ndim==1 else x,u[s.P:],np.ones((1,B))]); return s.W[0]@ua, ua
    def step(s,p,x,c):
        u=np.vstack([p,c]); a,ua=s.pre(u,x.reshape(1,-1)) if s.g else s.pre(u,x.reshape(1,-1))
        h=sig(a); ha=np.vstack([h,np.ones((1,h.shape[1]))]); o=sig(s.V@ha)
        return o[:s.P],o[s.P:],(ua,h,ha,o)
def train(net, Pd, X, N, iters, rng, warm=10, look=7, stride=2, lr=0.01, wd=0.03, clip=1.0):
    """Adam on J + weight decay, the gradient clipped to norm `clip`; returns the last batch's MSE per unit."""
    params = net.params()
    m = [np.zeros_like(q) for q in params]
    v = [np.zeros_like(q) for q in params]
    b1, b2 = 0.9, 0.999
    for it in range(1, iters + 1):
        grads = [g + wd * q for g, q in zip(gradient(net, Pd, X, rng, N, warm, look, stride), params)]
        nrm = np.sqrt(sum(np.sum(g * g) for g in grads))
        if nrm > clip:
            grads = [g * clip / nrm for g in grads]
        for i, (q, g) in enumerate(zip(params, grads)):
            m[i] = b1 * m[i] + (1 - b1) * g
            v[i] = b2 * v[i] + (1 - b2) * g * g
            q -= lr * (m[i] / (1 - b1 ** it)) / (np.sqrt(v[i] / (1 - b2 ** it)) + 1e-8)
    return batch_mse(net, Pd, X, np.random.default_rng(0), N, warm, look, stride)


def batch_mse(net, Pd, X, rng, N, warm, look, stride):
    L = warm + look
    S = np.arange(0, N - L + 1, stride)
    c = rng.uniform(0, 1, (net.C, len(S))); p = Pd[:, S]; tot = 0.0
    for t in range(L - 1):
        if t < warm:
            p = Pd[:, S + t]
        p, c, _ = net.step(p, X[S + t].astype(float), c)
        tot += np.sum((p - Pd[:, S + t + 1]) ** 2)
    return tot / (len(S) * (L - 1) * net.P)


def test(net,Pd,X,N,rng,tests=50,look=7,thr=0.15,succ=2,maxs=40):
    t=N; res=[]; steps=[]
    while len(res)<tests and t+maxs+look+2<Pd.shape[1]:
        c=rng.uniform(0,1,(net.C,1)); ok=0; n=0
        while n<maxs:
            pn,cn,_=net.step(Pd[:,[t]],np.array([float(X[t])]),c)
            err=np.abs(pn[:,0]-Pd[:,t+1]); c=cn; t+=1; n+=1
            ok=ok+1 if np.all(err<thr) else 0
            if ok>=succ: break
        steps.append(n)
        if ok<succ: continue
        p=Pd[:,[t]]; e=[]
        for k in range(look):
            p,c,_=net.step(p,np.array([float(X[t+k])]),c); e.append(np.mean((p[:,0]-Pd[:,t+k+1])**2))
        res.append(np.mean(e)); t+=look
    return np.mean(res),np.mean(steps)


def check_gradient():
    """The BPTT gradient of both nets against central differences, on random data."""
    rng = np.random.default_rng(0)
    T, P, C = 40, 5, 3
    Pd = rng.uniform(0.1, 0.9, (P, T))
    X = rng.integers(0, 2, T)
    worst = 0.0
    for gated in (False, True):
        net = Net(P, C, 4, gated, np.random.default_rng(1), scale=0.5)
        def loss():
            r = np.random.default_rng(5)
            L, S = 17, np.arange(0, T - 17 + 1, 2)
            c = r.uniform(0, 1, (C, len(S)))
            p, tot = Pd[:, S], 0.0
            for t in range(L - 1):
                if t < 10:
                    p = Pd[:, S + t]
                p, c, _ = net.step(p, X[S + t].astype(float), c)
                tot += 0.5 * np.sum((p - Pd[:, S + t + 1]) ** 2)
            return tot
        grads = gradient(net, Pd, X, np.random.default_rng(5), T)
        for q, g in zip(net.params(), grads):
            for idx in [(0, 0), (1, 2), (q.shape[0] - 1, q.shape[1] - 1)]:
                eps = 1e-6
                q[idx] += eps; jp = loss(); q[idx] -= 2 * eps; jm = loss(); q[idx] += eps
                num = (jp - jm) / (2 * eps)
                rel = abs(num - g[idx]) / max(1e-8, abs(num) + abs(g[idx]))
                worst = max(worst, rel)
                print(f"gated={gated} param{q.shape}{idx}: numeric {num:.8f} bptt {g[idx]:.8f}")
    print(f"largest relative difference {worst:.2e}")
    if worst > 1e-5:
        sys.exit("gradient check failed")


def gradient(net, Pd, X, rng, N, warm=10, look=7, stride=2):
    """dJ/dtheta of one batch (the same forward and backward as train(), no update)."""
    L = warm + look
    S = np.arange(0, N - L + 1, stride)
    B, P, C = len(S), net.P, net.C
    c = rng.uniform(0, 1, (C, B)); p = Pd[:, S]; cache = []
    for t in range(L - 1):
        x = X[S + t].astype(float)
        if t < warm:
            p = Pd[:, S + t]
        p, c, ch = net.step(p, x, c)
        cache.append((x, ch))
    gW = [np.zeros_like(w) for w in net.W]; gV = np.zeros_like(net.V)
    dp = np.zeros((P, B)); dc = np.zeros((C, B))
    for t in range(L - 2, -1, -1):
        x, (ua, h, ha, o) = cache[t]
        e = o[:P] - Pd[:, S + t + 1]
        dz = np.vstack([e + dp, dc]) * o * (1 - o)
        gV += dz @ ha.T
        dh = (net.V[:, :-1].T @ dz) * h * (1 - h)
        if net.g:
            d0, d1 = dh * (1 - x), dh * x
            gW[0] += d0 @ ua.T; gW[1] += d1 @ ua.T
            du = net.W[0][:, :-1].T @ d0 + net.W[1][:, :-1].T @ d1
            dpin, dcin = du[:P], du[P:]
        else:
            gW[0] += dh @ ua.T
            du = net.W[0][:, :-1].T @ dh
            dpin, dcin = du[:P], du[P + 1:]
        dp = dpin if t >= warm else np.zeros_like(dpin)
        dc = dcin
    return gW + [gV]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", nargs="?", help="a sweep of seed-*/learning.json (experiment learn --seeds)")
    ap.add_argument("--gated", action="store_true", help="the gated net (default: the paper's)")
    ap.add_argument("--hidden", type=int, default=20)
    ap.add_argument("--context", type=int, default=6)
    ap.add_argument("--iterations", type=int, default=20000)
    ap.add_argument("--weight-decay", type=float, default=0.03)
    ap.add_argument("--sequences", type=int, default=10)
    ap.add_argument("--samples", type=int, default=193)
    ap.add_argument("--check-gradient", action="store_true", help="check BPTT against finite differences and exit")
    a = ap.parse_args()
    if a.check_gradient:
        check_gradient()
        return
    if not a.dir:
        ap.error("DIR is required")
    files = sorted(glob.glob(os.path.join(a.dir, "seed-*", "learning.json")))[: a.sequences]
    if not files:
        sys.exit(f"gated_rnn_prototype: no seed-*/learning.json in {a.dir}")
    out = []
    for f in files:
        try:
            s = json.load(open(f))["sequence"]
            Pd = np.array([e["p"] for e in s], dtype=float).T
            X = np.array([int(e["x"]) for e in s])
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"gated_rnn_prototype: {f}: no readable sequence ({e})")
        if Pd.shape[0] != 5 or not np.isfinite(Pd).all() or Pd.shape[1] < a.samples + 60:
            sys.exit(f"gated_rnn_prototype: {f}: sequence[].p must be finite 5-vectors, more than {a.samples + 60} events")
        rng = np.random.default_rng(1)
        net = Net(5, a.context, a.hidden, a.gated, rng)
        t0 = time.time()
        mse = train(net, Pd, X, a.samples, a.iterations, rng, wd=a.weight_decay)
        m, st = test(net, Pd, X, a.samples, np.random.default_rng(2))
        out.append(m)
        print(f"{os.path.basename(os.path.dirname(f))}: train MSE {mse:.4f}, MSPE {m:.4f}, steps {st:.1f} ({time.time() - t0:.0f} s)", flush=True)
    print(f"{'gated' if a.gated else 'paper'} net {a.hidden}/{a.context}, weight decay {a.weight_decay}: "
          f"MSPE median {np.median(out):.4f} [{np.min(out):.4f}, {np.max(out):.4f}] over {len(out)} sequences")


if __name__ == "__main__":
    main()
