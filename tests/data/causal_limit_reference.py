#!/usr/bin/env python3
# Reference for tests/limit_test.cpp, independent of heavekit: the causal Wiener limit by the folded
# cepstrum (NumPy FFT, by default 2^21 points over |w| <= 16 pi rad/s) and a causal FIR Wiener filter (scipy.linalg.solve_toeplitz,
# fs 4 Hz, zero DC gain by a Lagrange condition), JONSWAP Hs 6 m, wp 0.63 rad/s, gamma 3.3, band 0.2-3 rad/s.
# Run: /usr/bin/python3 tests/data/causal_limit_reference.py SIGMA2 TAPS [LOG2N [OMEGA_MAX]]   (Debian 12: NumPy 1.24, SciPy 1.10)
import numpy as np, sys
from scipy.linalg import solve_toeplitz
def jonswap(w,hs,wp,gam=3.3):
    w=np.asarray(w,float); out=np.zeros_like(w); m=w>0; ww=w[m]
    s=np.where(ww<=wp,0.07,0.09)
    pm=5/16*hs**2*wp**4*ww**-5*np.exp(-1.25*(wp/ww)**4)
    out[m]=(1-0.287*np.log(gam))*pm*gam**np.exp(-0.5*((ww-wp)/(s*wp))**2); return out
hs,wp,s2=6.0,0.63,float(sys.argv[1]) if len(sys.argv)>1 else 1e-6
lo,hi=0.2,3.0
# continuous: cepstrum spectral factorization on a symmetric grid
N=2**int(sys.argv[3]) if len(sys.argv)>3 else 2**21
Om=float(sys.argv[4]) if len(sys.argv)>4 else 16*np.pi
dw=2*Om/N
w=(np.arange(N)-N//2)*dw
S=np.where((abs(w)>=lo)&(abs(w)<=hi),jonswap(abs(w),hs,wp),0.0)
Phi_p=np.pi*S   # two-sided, (1/2pi) int convention
Phi_aa=w**4*Phi_p+s2
total=np.sum(Phi_p)*dw/(2*np.pi)
nc=np.sum(Phi_p*s2/Phi_aa)*dw/(2*np.pi)
# min-phase factor: log|Psi| = 0.5 log Phi_aa; psi(t) causal
L=0.5*np.log(Phi_aa)
Lsh=np.fft.ifftshift(L)          # index 0 = omega 0
c=np.fft.ifft(Lsh)               # "cepstrum" in time (t = k*dt)
# causal part: keep t>=0 (k< N/2), double positive times, halve t=0
fold=np.zeros(N); fold[0]=1; fold[1:N//2]=2; fold[N//2]=1
# sign convention: numpy ifft uses e^{+i w t}: so index k -> t = k*dt positive time.
logPsi=np.fft.fft(c*fold)
Psi=np.exp(logPsi)               # min-phase (causal in e^{+iwt} convention) factor, |Psi|^2=Phi_aa
G=np.fft.ifftshift(-w**2*Phi_p)/np.conj(Psi)   # Phi_pa / Psi*
g=np.fft.ifft(G)                 # g[k] ~ (1/2pi) int G e^{iwt} dw * (2pi/(N dw)) ... scale below
dt=2*np.pi/(N*dw)
# Parseval: (1/2pi) int |G|^2 dw = sum |g_cont(t)|^2 dt, with g_cont(t_k) = g[k]*N*dw/(2pi)
gc=g*N*dw/(2*np.pi)
t=np.arange(N)*dt; t[N//2:]-=N*dt
E=np.abs(gc)**2*dt
print('check parseval', np.sum(E), np.sum(abs(G)**2)*dw/(2*np.pi))
caus=total-np.sum(E[t>=0])
print('total var %.5f rms %.4f'%(total,np.sqrt(total)))
print('noncausal rms %.5f  causal rms %.5f'%(np.sqrt(nc),np.sqrt(caus)))
for D in (0.5,1,2,5):
    print(' delay',D,'rms %.5f'%np.sqrt(total-np.sum(E[t>=-D])))
# FIR Wiener at fs with zero DC gain
fs=4.0; Ts=1/fs; Lt=int(sys.argv[2]) if len(sys.argv)>2 else 4000
wg=np.linspace(lo,hi,200001); Sg=jonswap(wg,hs,wp); dwg=wg[1]-wg[0]
tau=np.arange(Lt)*Ts
def cosint(f): return np.array([np.sum(Sg*f*np.cos(wg*x))*dwg for x in tau])
Rp0=np.sum(Sg)*dwg
Raa=cosint(wg**4); Raa[0]+=s2*fs
Rpa=-cosint(wg**2)
h=solve_toeplitz(Raa,Rpa)
mse=Rp0-h@Rpa
ones=np.ones(Lt); h1=solve_toeplitz(Raa,ones)
lam=(ones@h)/(ones@h1); hc=h-lam*h1
from scipy.linalg import toeplitz
msec=Rp0-2*hc@Rpa+hc@(toeplitz(Raa)@hc)
print('FIR fs %g L %d: rms %.5f, zero-DC %.5f, DC gain unconstrained %.3g'%(fs,Lt,np.sqrt(mse),np.sqrt(msec),h.sum()))
