"""Figures of two-craft tether studies (matplotlib, Agg), returned as PNG bytes.

Figures are drawn in memory and handed back as bytes, so the caller writes them
atomically (`lincoulomb.output.write_bytes_atomic`).
"""

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

__all__ = ["png_bytes", "response_figure"]


def png_bytes(fig, dpi=120):
    """Render a figure to PNG bytes and close it."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buffer.getvalue()


def response_figure(responses, title=""):
    """Fig. 5 of Natarajan & Schaub: dL, psi, theta (a) and the charge q1 (b) against orbits.

    Parameters
    ----------
    responses : dict
        Label -> `lincoulomb.response.Response`; "linear" is drawn solid, others dashed.
    """
    fig, axes = plt.subplots(4, 1, figsize=(7.5, 9.0), sharex=True)
    rows = (("dL", 1.0, "δL [m]"), ("psi", 1.0, "ψ [rad]"), ("theta", 1.0, "θ [rad]"), ("q1", 1e6, "q₁ [μC]"))
    for label, response in responses.items():
        style = "-" if label == "linear" else "--"
        for ax, (name, scale, ylabel) in zip(axes, rows):
            ax.plot(response.t_orbits, getattr(response, name) * scale, style, label=label, lw=1.2)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title(title or "(a) Coulomb tether motion")
    axes[3].set_title("(b) control charge q₁ (q₂ = −q₁)", fontsize=10)
    axes[-1].set_xlabel("time [orbits]")
    fig.tight_layout()
    return png_bytes(fig)
