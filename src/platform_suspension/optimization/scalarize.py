"""Scalarisations: one number per design from a problem's objective arrays.

:class:`WeightedSum` is the study's criterion (Eq. 27):

    f_op = w f_1 / f_1,nom + (1 - w) f_2 / f_2,nom,

with f_1 = f_acc (RMS of the weighted acceleration, Eq. 28), f_2 = f_disp (RMS relative
displacement, Eq. 29) and the nominal values those objectives at the midpoint of the search
intervals. The paper prints the second weight as "(w - 1)", which would reward travel; the
intended weight is 1 - w (with w = 0.9 both terms are positive and comfort dominates).
A scalarisation is applied on top of a :class:`~platform_suspension.optimization.Problem`,
so the same problem can later feed a multi-objective algorithm without one.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError

#: The study's weight of the comfort term in Eq. 27 [-].
DEFAULT_WEIGHT = 0.9


def validate_weight(weight) -> float:
    """Return `weight` as a float, or raise :class:`InputError` unless 0 < weight < 1.

    At w = 0 or w = 1 one objective drops out of Eq. 27 and the optimum runs to an interval
    bound, so both ends are excluded.
    """
    try:
        w = float(weight)
    except (TypeError, ValueError):
        raise InputError(f"objective weight must be a number, got {weight!r}; use a value between 0 and 1, e.g. 0.9") from None
    if not (np.isfinite(w) and 0.0 < w < 1.0):
        raise InputError(f"objective weight must lie strictly between 0 and 1, got {weight!r}; use e.g. 0.9")
    return w


def weighted_objective(f_1, f_2, f_1_nominal, f_2_nominal, weight=DEFAULT_WEIGHT):
    r"""Weighted sum of two normalised objectives (Eq. 27).

    .. math:: f_{op} = w \frac{f_1}{f_{1,nom}} + (1 - w) \frac{f_2}{f_{2,nom}}

    Parameters
    ----------
    f_1, f_2 : array_like
        The objectives (in the study: f_acc [m/s^2], Eq. 28, and f_disp [m], Eq. 29).
    f_1_nominal, f_2_nominal : float
        The same objectives at the nominal design, in their units.
    weight : float, default 0.9
        Weight w of the first objective, 0 < w < 1 [-].

    Returns
    -------
    numpy.ndarray or float
        f_op [-]; 1 at the nominal design.

    References
    ----------
    .. [1] The study, Eq. 27 (with the weight of the second term read as 1 - w).
    """
    w = validate_weight(weight)
    for label, value in (("first nominal objective", f_1_nominal), ("second nominal objective", f_2_nominal)):
        if not (np.isfinite(value) and value > 0):
            raise InputError(
                f"{label} must be positive and finite, got {value!r}; "
                "the nominal design must move the platform (check the excitation and the intervals)"
            )
    return w * np.asarray(f_1) / f_1_nominal + (1.0 - w) * np.asarray(f_2) / f_2_nominal


@dataclass(frozen=True)
class WeightedSum:
    """Eq. 27: ``w F[:, a] / nominal_a + (1 - w) F[:, b] / nominal_b``.

    Parameters
    ----------
    weight : float, default 0.9
        w, the weight of the first objective of `objectives`, 0 < w < 1 [-].
    objectives : (str, str), default ("f_acc", "f_disp")
        The two objective names of the problem it combines, weighted w and 1 - w.
    nominal : mapping or None
        ``{objective: value}`` normalisers. None (default): the objectives at the midpoint
        of the search intervals, computed once by :meth:`prepare` (one evaluation).

    References
    ----------
    .. [1] The study, Eq. 27.
    """

    weight: float = DEFAULT_WEIGHT
    objectives: tuple[str, str] = ("f_acc", "f_disp")
    nominal: Mapping[str, float] | None = field(default=None)
    nominal_x: np.ndarray | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "weight", validate_weight(self.weight))
        objectives = tuple(self.objectives)
        if len(objectives) != 2 or objectives[0] == objectives[1]:
            raise InputError(f"a weighted sum combines two distinct objectives, got {list(objectives)}")
        object.__setattr__(self, "objectives", objectives)
        if self.nominal is not None:
            nominal = {str(k): float(v) for k, v in dict(self.nominal).items()}
            missing = [o for o in objectives if o not in nominal]
            if missing:
                raise InputError(f"nominal value of {missing[0]!r} missing; give one per objective")
            object.__setattr__(self, "nominal", nominal)

    @property
    def prepared(self) -> bool:
        return self.nominal is not None

    def prepare(self, problem) -> tuple["WeightedSum", int]:
        """Bind to `problem`: compute the nominal objectives at the interval midpoints if unset.

        Returns
        -------
        WeightedSum
            A copy with `nominal` set.
        int
            Designs evaluated (1 if the nominal was computed, else 0).
        """
        missing = [o for o in self.objectives if o not in problem.objectives]
        if missing:
            raise InputError(f"{problem.name}: no objective {missing[0]!r} to weight; it has {', '.join(problem.objectives)}")
        if self.nominal is not None:
            return self, 0
        x = problem.midpoint
        F = problem.evaluate(x[None, :])
        nominal = {o: float(F[0, problem.objectives.index(o)]) for o in self.objectives}
        return replace(self, nominal=nominal, nominal_x=x), 1

    def __call__(self, F, objectives: Sequence[str]) -> np.ndarray:
        """f_op of each row of `F` (columns named by `objectives`) [-]."""
        if self.nominal is None:
            raise InputError("the weighted sum has no nominal values; call prepare(problem) first")
        a, b = (list(objectives).index(o) for o in self.objectives)
        return weighted_objective(F[:, a], F[:, b], self.nominal[self.objectives[0]],
                                  self.nominal[self.objectives[1]], self.weight)
