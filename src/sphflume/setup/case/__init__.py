"""Case files: TOML, checked by a pydantic schema.

A case file is read once, validated here, and from then on only the validated ``Case`` flows
down the chain (case → particles → simulation → files). Three modules: ``schema`` (the
sections and their checks), ``variants`` (named variant tables and dotted overrides) and
``loading`` (file or built-in name → validated case).
"""
from sphflume.setup.case.schema import *  # noqa: F401,F403
from sphflume.setup.case.schema import CaseError, Case  # noqa: F401
from sphflume.setup.case.variants import UNSET, VARIANT_GROUPS  # noqa: F401
from sphflume.setup.case.loading import builtin_cases, case_from_dict, load_case  # noqa: F401
