"""Short-term extreme statistics and confidence intervals for simulated records.

* :mod:`.extremes` - Ochi's extreme (paper eq. 7) and the counts it needs.
* :mod:`.weibull` - Weibull fit of water-volume maxima (eq. 8), V_m.
* :mod:`.intervals` - Clopper-Pearson, bootstrap (BCa / percentile) of the
  pooled Ochi extreme, mean time to failure with a censored-exponential interval.
* :mod:`.campaign` - campaign cells pooled over realisations, operational limits.
"""
from .campaign import campaign_limits, line_limit, summarise_cell, table1_matrices
from .extremes import (
                       HOURS_3_S,
                       check_risk,
                       count_exceedances,
                       count_periods,
                       count_upcrossings,
                       event_maxima,
                       ochi_extreme,
                       rayleigh_max_exceedance,
                       scaled_count,
)
from .intervals import (
                       Interval,
                       bootstrap_interval,
                       bootstrap_interval_weighted,
                       clopper_pearson,
                       mttf_exponential,
                       ochi_extreme_interval,
                       pooled_ochi_extreme,
)
from .weibull import (
                       WeibullExtreme,
                       WeibullFit,
                       fisher_covariance,
                       fit_weibull_least_squares,
                       fit_weibull_ml,
                       rice_bin_count,
                       weibull_extreme,
)

__all__ = [
    "HOURS_3_S", "Interval", "WeibullExtreme", "WeibullFit", "bootstrap_interval", "bootstrap_interval_weighted",
    "campaign_limits", "line_limit", "summarise_cell", "table1_matrices",
    "check_risk", "clopper_pearson", "count_exceedances", "count_periods", "count_upcrossings", "event_maxima",
    "fisher_covariance", "fit_weibull_least_squares", "fit_weibull_ml", "mttf_exponential", "ochi_extreme",
    "ochi_extreme_interval", "pooled_ochi_extreme", "rayleigh_max_exceedance", "rice_bin_count",
    "scaled_count", "weibull_extreme",
]
