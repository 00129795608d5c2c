"""``Table``: the named indices of one flat array, each with its unit, doc and configuration
key; and the Markdown table the docs show of one."""

from enum import IntEnum


class Table(IntEnum):
    """Named indices of one array: the value is the position, ``unit`` and ``doc`` describe it
    and ``key`` names the configuration key it comes from, if any (a member is declared as
    ``name = unit, doc`` or ``name = unit, doc, key``)."""

    unit: str
    doc: str
    key: str | None

    def __new__(cls, unit: str, doc: str = "", key: str | None = None) -> "Table":
        return cls.member(unit, doc, key)

    @classmethod
    def member(cls, unit: str, doc: str, key: str | None) -> "Table":
        """The next member of ``cls``: for a table whose members are declared otherwise (its
        own ``__new__``: ``layout.user.Sig``)."""
        value = len(cls.__members__)
        member = int.__new__(cls, value)
        member._value_ = value
        member.unit = unit
        member.doc = doc
        member.key = key
        return member


def markdown_table(table: type[Table]) -> str:
    """The members of ``table`` as a Markdown table (name, unit, meaning), for the docs."""
    rows = [f"| `{m.name}` | {m.unit} | {m.doc} |" for m in table]
    return "\n".join(["| column | unit | meaning |", "|---|---|---|", *rows])
