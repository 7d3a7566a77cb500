"""Programmed reels (section 6.2): rho_o(t) follows a profile of the free motion.

The profile is the tether lengths of the same set-up in free flight (or a recording), so an
unperturbed formation never loads its tethers; perturbations meet a spring that restores the
programmed pattern. Listing F.3 gives the spring a 1 cm dead band; a reel does that by paying
out to the current length when it is within the dead band of the profile.
"""
import numpy as np

from tether_sim.core.snapshot import Command, FormationSnapshot


class ProgrammedReels:
    name = 'programmed_reels'

    def __init__(self, profile_t: np.ndarray, profile_length: np.ndarray, deadband_m: float = 0.01):
        self.profile_t = np.asarray(profile_t, float)
        self.profile_length = np.asarray(profile_length, float)   # (K, T)
        self.deadband_m = deadband_m

    def setpoint(self, t: float) -> np.ndarray:
        """rho_o(t), interpolated linearly between profile samples, held past the end."""
        return np.array([np.interp(t, self.profile_t, col) for col in self.profile_length.T])

    def command(self, snap: FormationSnapshot) -> Command:
        target = self.setpoint(snap.t)
        within = np.abs(snap.tether_length - target) < self.deadband_m
        return Command(unstretched_length=np.where(within, snap.tether_length, target))
