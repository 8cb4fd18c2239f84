"""The contact law: linear spring-dashpot with history, one restitution for every pair.

Units: lengths in d_s, masses in m_s (the small particle's mass), time in sqrt(d_s/g), so
stiffnesses are in m_s g / d_s and damping rates in sqrt(g/d_s).

Normal force (LAMMPS ``pair_style granular``, ``hooke`` with ``damping mass_velocity``)::

    F_n = k_n delta - eta m_eff v_n,        m_eff = m_i m_j / (m_i + m_j)

(``m_eff = m`` of the mover when the other particle is frozen). This is a damped oscillator
``m_eff delta'' + eta m_eff delta' + k_n delta = 0`` with natural frequency
``omega0 = sqrt(k_n / m_eff)`` and damping ratio ``zeta = eta / (2 omega0)``. Its normal
restitution is ``e = exp(-pi zeta / sqrt(1 - zeta^2))``; inverting,

    zeta  = -ln e / sqrt(pi^2 + ln^2 e)
    eta   = 2 zeta sqrt(k_n / m_eff)                      (per type pair)
    t_c   = pi / (omega0 sqrt(1 - zeta^2))                (collision time)

Debian's LAMMPS 20220106 has no ``damping coeff_restitution``, so ``eta`` is computed here
for every type pair from that pair's effective mass.

The deck sees a contact law only through :class:`ContactLaw` (the coefficients of every type
pair and of a sphere against the frozen wall, the time step, the deck's comment on the law);
:class:`LinearSpringDashpot` is this one. Another law (say Hertzian) is one more class.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping, Protocol, Sequence

from scene.solids import sphere_volume

#: density that makes the smallest sphere (d = 1) weigh 1, so ``m_s = 1`` in LAMMPS units
DENSITY = 6.0 / math.pi

#: tangential damping as a fraction of the normal damping (``xgammat``). Zero, as in
#: Silbert et al. 2001 and LAMMPS bench/in.chute (dampflag 0): the tangential force is the
#: history spring capped by Coulomb friction.
TANGENTIAL_DAMPING_FRACTION = 0.0


def sphere_mass(d: float, density: float = DENSITY) -> float:
    """Mass of a sphere of diameter ``d`` (d_s) in m_s when ``density`` is 6/pi."""
    return density * sphere_volume(d)


def effective_mass(m_i: float, m_j: float | None) -> float:
    """Reduced mass of a pair; ``m_j = None`` means j is frozen (then m_eff = m_i)."""
    return m_i if m_j is None else m_i * m_j / (m_i + m_j)


def damping_ratio(restitution: float) -> float:
    """Damping ratio zeta of the linear dashpot that gives normal restitution ``e``."""
    if not 0.0 < restitution < 1.0:
        raise ValueError(f"restitution must lie in (0, 1), got {restitution}")
    ln_e = math.log(restitution)
    return -ln_e / math.sqrt(math.pi ** 2 + ln_e ** 2)


def pair_damping(kn: float, m_eff: float, restitution: float) -> float:
    """Damping rate ``eta`` (1/time, LAMMPS ``mass_velocity`` coefficient) for one pair.

    Parameters
    ----------
    kn : float
        Normal stiffness, m_s g / d_s.
    m_eff : float
        Effective mass of the pair, m_s.
    restitution : float
        Wanted normal restitution coefficient ``e`` in (0, 1).

    Returns
    -------
    float
        ``2 zeta sqrt(kn / m_eff)`` in sqrt(g / d_s).
    """
    return 2.0 * damping_ratio(restitution) * math.sqrt(kn / m_eff)


def collision_time(kn: float, m_eff: float, restitution: float) -> float:
    """Duration of a binary collision, ``pi / (omega0 sqrt(1 - zeta^2))``, in sqrt(d_s/g)."""
    zeta = damping_ratio(restitution)
    return math.pi / (math.sqrt(kn / m_eff) * math.sqrt(1.0 - zeta ** 2))


@dataclasses.dataclass(frozen=True)
class PairCoeff:
    """Contact coefficients of one LAMMPS type pair (``i <= j``)."""

    i: int
    j: int
    m_eff: float
    kn: float
    kt: float
    damping: float
    friction: float
    collision_time: float

    def granular_args(self) -> str:
        """``hooke`` arguments of ``pair_coeff i j ...`` and ``fix wall/gran granular ...``."""
        return (f"hooke {self.kn:.10g} {self.damping:.10g} "
                f"tangential linear_history {self.kt:.10g} {TANGENTIAL_DAMPING_FRACTION:g} "
                f"{self.friction:.10g} damping mass_velocity")


def pair_table(diameters: Sequence[float], base_d: float | None, contact: Mapping[str, float],
               density: float = DENSITY) -> list[PairCoeff]:
    """Coefficients for every type pair: flowing types 1..N, frozen base type N+1.

    Parameters
    ----------
    diameters : sequence of float
        Diameters of the flowing species (d_s), type ``k+1`` for ``diameters[k]``.
    base_d : float or None
        Diameter of the frozen base particles (type N+1); ``None``: no base type.
    contact : mapping
        The scene's ``dem.contact`` (``kn``, ``kt_over_kn``, ``friction``, ``restitution``).
    density : float
        Particle density; 6/pi makes m_s = 1.

    Returns
    -------
    list of PairCoeff
        Pairs ``(i, j)`` with ``i <= j``; base-base last (it acts only while the base settles).
    """
    kn, e = float(contact["kn"]), float(contact["restitution"])
    kt, mu = kn * float(contact["kt_over_kn"]), float(contact["friction"])
    masses = [sphere_mass(d, density) for d in diameters]
    n = len(masses)
    pairs = []
    for i in range(n):
        for j in range(i, n):
            m_eff = effective_mass(masses[i], masses[j])
            pairs.append(PairCoeff(i + 1, j + 1, m_eff, kn, kt, pair_damping(kn, m_eff, e), mu,
                                   collision_time(kn, m_eff, e)))
    if base_d is not None:
        for i in range(n):
            # the base is frozen: LAMMPS then uses the mover's mass as m_eff
            m_eff = effective_mass(masses[i], None)
            pairs.append(PairCoeff(i + 1, n + 1, m_eff, kn, kt, pair_damping(kn, m_eff, e), mu,
                                   collision_time(kn, m_eff, e)))
        # base-base acts only while the base settles (before it is frozen, the pair excluded)
        m_b = sphere_mass(base_d, density)
        m_eff = effective_mass(m_b, m_b)
        pairs.append(PairCoeff(n + 1, n + 1, m_eff, kn, kt, pair_damping(kn, m_eff, e), mu,
                               collision_time(kn, m_eff, e)))
    return pairs


def time_step(pairs: Sequence[PairCoeff], collision_steps: float) -> float:
    """Time step: the shortest pair collision time over ``collision_steps``, rounded down
    to ``1 / n`` with ``n`` an integer, so that every whole time unit is a whole number of steps."""
    t_c = min(p.collision_time for p in pairs)
    return 1.0 / math.ceil(collision_steps / t_c)


class ContactLaw(Protocol):
    """What the deck needs of a contact law (LAMMPS ``pair_style granular``)."""

    #: the time step is the shortest pair collision time over this (rounded down to 1/n)
    collision_steps: float

    def pairs(self, diameters: Sequence[float], base_d: float | None) -> list[PairCoeff]:
        """Coefficients of every type pair: flowing types 1..N, frozen base type N+1 (last)."""

    def wall(self, d: float) -> PairCoeff:
        """Coefficients of a sphere of diameter ``d`` against a frozen flat wall (``fix wall/gran``)."""

    def time_step(self, pairs: Sequence[PairCoeff]) -> float:
        """The integration time step for these pairs."""

    def pair_args(self, pair: PairCoeff) -> str:
        """The ``pair_coeff`` arguments after the two types (also those of ``fix wall/gran granular``)."""

    def comment(self) -> list[str]:
        """Lines (without ``#``) saying in the deck what the law is and how it was parametrised."""

    def settings(self) -> dict[str, Any]:
        """The law's settings as the scene gave them (recorded in ``dem.json``)."""


@dataclasses.dataclass(frozen=True)
class LinearSpringDashpot:
    """Linear spring-dashpot with tangential history and Coulomb friction, one normal
    restitution for every pair (module doc); the scene's ``dem.contact``."""

    kn: float
    kt_over_kn: float
    friction: float
    restitution: float
    collision_steps: float

    @classmethod
    def from_scene(cls, contact: Mapping[str, float]) -> "LinearSpringDashpot":
        return cls(**{f.name: float(contact[f.name]) for f in dataclasses.fields(cls)})

    def settings(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def pairs(self, diameters: Sequence[float], base_d: float | None) -> list[PairCoeff]:
        return pair_table(diameters, base_d, self.settings())

    def wall(self, d: float) -> PairCoeff:
        m = sphere_mass(d)
        return PairCoeff(0, 0, m, self.kn, self.kn * self.kt_over_kn, pair_damping(self.kn, m, self.restitution),
                         self.friction, 0.0)

    def time_step(self, pairs: Sequence[PairCoeff]) -> float:
        return time_step(pairs, self.collision_steps)

    def pair_args(self, pair: PairCoeff) -> str:
        return pair.granular_args()

    def comment(self) -> list[str]:
        return [
            "Contact law: linear spring-dashpot with tangential history (pair_style granular).",
            f"  k_n = {self.kn:g} m_s g/d_s, k_t = {self.kt_over_kn:.6g} k_n, friction "
            f"{self.friction:g}, no tangential damping",
            f"  restitution e = {self.restitution:g} for EVERY pair: damping = 2 zeta sqrt(k_n/m_eff),",
            f"  zeta = -ln e / sqrt(pi^2 + ln^2 e) = {damping_ratio(self.restitution):.6f},",
            "  m_eff = m_i m_j/(m_i + m_j) (frozen base: m of the mover)",
            "  (this LAMMPS has no 'damping coeff_restitution', so each pair gets its own value)",
        ]


def contact_law(contact: Mapping[str, float]) -> ContactLaw:
    """The contact law of a scene's ``dem.contact`` (the one law the schema offers today)."""
    return LinearSpringDashpot.from_scene(contact)
