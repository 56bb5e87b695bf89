r"""Gain, phase and stability margins of a SISO loop, in closed form on its polynomials (NumPy only).

The loop :math:`L(s) = C (sI - A)^{-1} B` is the ratio of two polynomials,
:math:`L = n/d` with :math:`d(s) = \det(sI - A)` and
:math:`n(s) = \det(sI - A + BC) - d(s)` (SciPy's ``ss2tf``). On the imaginary
axis, :math:`s = j\omega`:

* phase crossovers (where the gain margins are read) are the real
  :math:`\omega \ge 0` at which :math:`\mathrm{Im}\,L(j\omega) = 0` with
  :math:`L \le 0`; the gain margins are :math:`1/|L|` there;
* gain crossovers are the :math:`\omega > 0` at which
  :math:`|n(j\omega)|^2 = |d(j\omega)|^2`; the phase margins are
  :math:`\arg L + 180°` there;
* the stability margin is the smallest :math:`|1 + L(j\omega)|`.

These are the definitions and the polynomial method of python-control's
`stability_margins` (``method="poly"``), written out so that the check path
needs neither python-control nor SciPy's signal module (their import costs a
second on every ``lincoulomb check``); the tests assert that both give the same
numbers. Like python-control, the single gain margin reported is the one whose
log is smallest in magnitude and the phase margin the one smallest in
magnitude.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["LoopMargins", "loop_polynomials", "loop_margins", "frequency_response"]


def loop_polynomials(a, b, c):
    """(numerator, denominator) of C (sI - A)^-1 B, highest power first, leading zeros removed."""
    a, b, c = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (a, b, c))
    den = np.poly(a)
    num = np.poly(a - b @ c) + (0.0 - 1.0) * den
    return _trim(num), _trim(den)


def _trim(p):
    nonzero = np.flatnonzero(p)
    return np.zeros(1) if nonzero.size == 0 else p[nonzero[0]:]


def _iw(p):
    return (1j) ** np.arange(len(p) - 1, -1, -1) * p


def _sqr(p_iw):
    return np.real(np.polymul(p_iw, p_iw.conj()))


def _real_roots(p, above, strict):
    w = np.roots(p)
    w = np.real(w[np.isreal(w)])
    return w[w > above] if strict else w[w >= above]


def _evaluate(num, den, w):
    s = 1j * np.asarray(w, dtype=float)
    with np.errstate(all="ignore"):
        return np.polyval(num, s) / np.polyval(den, s)


def frequency_response(a, b, c, w):
    """C (j w I - A)^-1 B for every frequency of ``w`` at once (one batched solve)."""
    a, b, c = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (a, b, c))
    w = np.asarray(w, dtype=float)
    stack = 1j * w[:, None, None] * np.eye(a.shape[0]) - a
    return (c @ np.linalg.solve(stack, np.broadcast_to(b, (w.size,) + b.shape)))[:, 0, 0]


@dataclass(frozen=True)
class LoopMargins:
    """All crossings of a loop and the margins read at them (see the module docstring).

    Attributes
    ----------
    gain_margins, phase_crossovers : ndarray
        1/|L| at every phase crossover, and those frequencies (sorted).
    phase_margins_deg, gain_crossovers : ndarray
        arg L + 180 deg at every gain crossover, and those frequencies (sorted).
    stability_margins, stability_frequencies : ndarray
        Local minima of |1 + L| and where they are.
    """

    gain_margins: np.ndarray
    phase_crossovers: np.ndarray
    phase_margins_deg: np.ndarray
    gain_crossovers: np.ndarray
    stability_margins: np.ndarray
    stability_frequencies: np.ndarray

    @property
    def gain_margin(self):
        """The gain margin nearest to 1 on a log scale (inf without phase crossover)."""
        gm = self.gain_margins
        if not gm.size or np.isinf(gm).all():
            return float("inf")
        with np.errstate(all="ignore"):
            return float(gm[np.abs(np.log(gm)) == np.min(np.abs(np.log(gm)))][0])

    @property
    def phase_crossover(self):
        gm = self.gain_margins
        if not gm.size or np.isinf(gm).all():
            return float("nan")
        with np.errstate(all="ignore"):
            return float(self.phase_crossovers[np.abs(np.log(gm)) == np.min(np.abs(np.log(gm)))][0])

    @property
    def phase_margin_deg(self):
        """The phase margin smallest in magnitude (inf without gain crossover)."""
        pm = self.phase_margins_deg
        return float(pm[np.abs(pm) == np.min(np.abs(pm))][0]) if pm.size else float("inf")

    @property
    def gain_crossover(self):
        pm = self.phase_margins_deg
        return float(self.gain_crossovers[np.abs(pm) == np.min(np.abs(pm))][0]) if pm.size else float("nan")

    @property
    def stability_margin(self):
        """The smallest local minimum of |1 + L| (inf when there is none)."""
        return float(np.min(self.stability_margins)) if self.stability_margins.size else float("inf")


def loop_margins(a, b, c, epsw=0.0):
    """The `LoopMargins` of the loop C (sI - A)^-1 B (continuous time, one input and one output)."""
    num, den = loop_polynomials(a, b, c)
    num_iw, den_iw = _iw(num), _iw(den)
    # phase crossovers: Im L(jw) = 0 and L <= 0
    w180 = _real_roots(np.polysub(np.polymul(num_iw.imag, den_iw.real), np.polymul(num_iw.real, den_iw.imag)),
                       epsw, strict=False)
    r180 = _evaluate(num, den, w180)
    keep = r180 <= 0.0
    w180, r180 = w180[keep], r180[keep]
    order = np.argsort(w180)
    w180, r180 = w180[order], r180[order]
    # gain crossovers: |n(jw)| = |d(jw)|
    wc = _real_roots(np.polysub(_sqr(num_iw), _sqr(den_iw)), epsw, strict=True)
    order = np.argsort(wc)
    wc = wc[order]
    rc = _evaluate(num, den, wc)
    # local minima of |1 + L|: zero derivative of |n + d|^2 / |d|^2 with a positive second derivative
    top, bottom = _sqr(np.polyadd(num_iw, den_iw)), _sqr(den_iw)
    slope = np.polysub(np.polymul(np.polyder(top), bottom), np.polymul(np.polyder(bottom), top))
    ws = _real_roots(slope, epsw, strict=True)
    ws = ws[np.polyval(np.polyder(slope), ws) > 0.0]
    ws = np.sort(ws)
    with np.errstate(all="ignore"):
        gm = 1.0 / np.abs(r180)
    return LoopMargins(gain_margins=gm, phase_crossovers=w180,
                       phase_margins_deg=np.remainder(np.angle(rc, deg=True), 360.0) - 180.0, gain_crossovers=wc,
                       stability_margins=np.abs(_evaluate(num, den, ws) + 1.0), stability_frequencies=ws)
