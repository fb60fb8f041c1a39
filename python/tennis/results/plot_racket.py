"""Plot of a ball-on-racket impact (needs the ``plot`` extra: matplotlib)."""

from __future__ import annotations

from tennis.results.plot import _pyplot


def plot_racket_impact(result, path) -> None:
    """Normal and tangential force, bed deflection and string tension rise against time."""
    plt = _pyplot()
    h, s = result.history, result.summary
    t_ms = h["time"] * 1e3
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    ax[0].plot(t_ms, h["normal_force"], label="normal")
    ax[0].plot(t_ms, h["tangential_force_along_travel"], label="tangential (along travel)")
    ax[0].axhline(0.0, color="k", lw=0.5)
    ax[0].set(xlabel="time [ms]", ylabel="force on ball [N]", title="Contact force")
    ax[0].legend()
    ax[1].plot(t_ms, h["bed_deflection"] * 1e3)
    ax[1].set(xlabel="time [ms]", ylabel="peak bed deflection [mm]", title="String-bed")
    ax[2].plot(t_ms, h["string_tension_change"])
    ax[2].set(xlabel="time [ms]", ylabel="largest string tension rise [N]", title="Tension")
    i = s["inbound"]
    fig.suptitle(f"{i['mount']} {i['speed']:.0f} m/s at {i['angle_deg']:.0f} deg, spin {i['spin']:.0f} rad/s -> "
                 f"{s['rebound_speed']:.2f} m/s, spin {s['rebound_spin']:.0f} rad/s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
