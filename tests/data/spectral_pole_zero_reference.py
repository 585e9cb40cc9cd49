#!/usr/bin/env python3
# Reference for tests/spectral_test.cpp: the spectrum-weighted mean-square error of the pole-zero
# filter on the realistic-mems sea (JONSWAP Hs 4 m, gamma 3.3, through the 8 s / 0.4 RAO, band
# 0.35-4.8 wp; 60 ug/sqrt(Hz), qb = 3 (15 ug)^2/100 s), minimized by SciPy Nelder-Mead, independently of
# heavekit (its own quadrature, scipy.signal.tf2ss + solve_continuous_lyapunov for the variances).
# Run: /usr/bin/python3 tests/data/spectral_pole_zero_reference.py TP   (Debian 12, SciPy 1.10)
# Spectrum-weighted true MSE of Hpz on the realistic-mems sea (heave through the RAO), noise and drift included;
# minimize over (wc, K, z, p) to see what the family can reach at all.
import numpy as np, sys
from scipy import optimize, integrate, signal
g=9.80665
def jonswap(w,hs,wp,gam=3.3):
    w=np.asarray(w,float); s=np.where(w<=wp,0.07,0.09)
    pm=5/16*hs**2*wp**4*w**-5*np.exp(-1.25*(wp/w)**4)
    return (1-0.287*np.log(gam))*pm*gam**np.exp(-0.5*((w-wp)/(s*wp))**2)
def rao(w,T=8.0,z=0.4):
    wn=2*np.pi/T; return wn**2/(wn**2-w**2+2j*z*wn*w)
tp=float(sys.argv[1]) if len(sys.argv)>1 else 20
hs=4.0; wp=2*np.pi/tp
s2=(60e-6*g)**2/2; qb=3*(15e-6*g)**2/100
w=np.linspace(0.35*wp,4.8*wp,20000)  # synthesis band
Sh=jonswap(w,hs,wp)*abs(rao(w))**2
dw=w[1]-w[0]
m0=np.sum(Sh)*dw; print('heave Hs',4*np.sqrt(m0),'amp',np.sqrt(2*m0),'tol',max(0.05,0.05*np.sqrt(2*m0)))
def H(x,s):
    wc,K,zr,pr=x; z=zr*wc; p=pr*wc; D=s*s+np.sqrt(2)*wc*s+wc*wc
    return s*s/D**2*K*(s-z)/(s-p)
def var(num,den):
    # (1/2pi) int |num/den|^2 dw over R, by lyapunov via scipy
    A,B,C,Dd=signal.tf2ss(num,den)
    from scipy.linalg import solve_continuous_lyapunov
    P=solve_continuous_lyapunov(A,-B@B.T); return float(C@P@C.T)
def mse(x):
    wc,K,zr,pr=x
    if wc<=0 or pr>=0: return (1e9,)*4
    s=1j*w; e=1+w**2*H(x,s)
    wave=np.sum(abs(e)**2*Sh)*dw
    z=zr*wc;p=pr*wc
    d1=np.polymul([1,np.sqrt(2)*wc,wc*wc],[1,np.sqrt(2)*wc,wc*wc]); den=np.polymul(d1,[1,-p])
    noise=s2*var(np.polymul([K,-K*z],[1,0,0]),den)
    drift=qb*var(np.polymul([K,-K*z],[1,0]),den)
    return wave+noise+drift, wave, noise, drift
best=None
for wc0 in (0.02,0.04,0.08):
  for K0 in (0.8,1.2):
    for zr in (-0.5,-2):
      for pr in (-0.3,-1):
        r=optimize.minimize(lambda x: mse(x)[0] if x[3]<-0.01 and x[0]>1e-3 else 1e9,[wc0,K0,zr,pr],method='Nelder-Mead',options=dict(maxiter=4000,xatol=1e-8,fatol=1e-12))
        if best is None or r.fun<best.fun: best=r
x=best.x; t=mse(x); print('best PZ (free): x',x,'rms %.4f wave %.4f noise %.4f drift %.4f'%tuple(np.sqrt(v) for v in t))
# with the constraint p/wc <= -0.25 etc as heavekit
cons=lambda x: mse(x)[0] if (x[3]<=-0.25 and x[1]>=0.5 and x[1]<=2 and x[2]<=0 and x[2]>=-20 and x[3]>=-20 and x[1]*x[2]/x[3]>=0.5) else 1e9
best2=None
for wc0 in (0.02,0.04,0.08):
  for K0 in (0.8,1.2):
    for zr in (-0.5,-2):
      for pr in (-0.3,-1):
        r=optimize.minimize(cons,[wc0,K0,zr,min(pr,-0.26)],method='Nelder-Mead',options=dict(maxiter=4000,xatol=1e-8,fatol=1e-12))
        if best2 is None or r.fun<best2.fun: best2=r
x=best2.x; t=mse(x); print('best PZ (heavekit bounds): x',x,'rms %.4f wave %.4f noise %.4f drift %.4f'%tuple(np.sqrt(v) for v in t))
# standard
r=optimize.minimize_scalar(lambda wc: mse([wc,1,-1,-1])[0],bounds=(0.003,0.3),method='bounded'); print('best std wc %.4f rms %.4f'%(r.x,np.sqrt(r.fun)))
