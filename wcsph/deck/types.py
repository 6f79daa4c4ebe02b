"""The value types deck keys are built from (pydantic v2): strict scalars, pairs, and the base model.

Strict: a TOML integer is not silently a float where a float is asked for, nor a string a number;
``Model`` forbids unknown keys and infinities and validates defaults too.
"""

from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, Strict

Float = Annotated[float, Strict()]
Pos = Annotated[float, Strict(), Field(gt=0)]
NonNeg = Annotated[float, Strict(), Field(ge=0)]
Fraction = Annotated[float, Strict(), Field(ge=0, le=1)]
Int = Annotated[int, Strict()]
Pair = Annotated[list[Float], Field(min_length=2, max_length=2)]


def _ordered(v):
    if not v[0] < v[1]:
        raise ValueError("needs [lo, hi] with lo < hi")
    return v


Span = Annotated[Pair, AfterValidator(_ordered)]
Text = Annotated[str, Strict()]
#: a name that becomes a file or folder name (the run's runs/<name>/, a gauge's <name>.csv): no path
FILE_NAME = r"^[A-Za-z0-9][A-Za-z0-9._-]*$"
Name = Annotated[str, Strict(), Field(pattern=FILE_NAME, max_length=100)]
Bool = Annotated[bool, Strict()]


class Model(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


def _apart(v):
    if v[0] == v[1]:
        raise ValueError("needs [start, end] with start != end")
    return v


Ends = Annotated[Pair, AfterValidator(_apart)]  # [start, end] in either order, start != end
