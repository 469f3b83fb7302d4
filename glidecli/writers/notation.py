"""The project's plain-text notation typeset: the spec's equations and notes, the errata, the
validity map's sentences and the computed notes write mathematics in ASCII (``u = sqrt(-sin
gamma)``, ``eta_low``, ``kg/m^3``, ``|gamma1|``, ``V1/V_circ``) or half in Unicode (``γa``,
``u1²``, ``αn,max``).  :func:`parse` cuts such a text into prose and formulas; a formula is
a run of symbols holding at least one sure sign of mathematics (a Greek letter, a subscript,
a power, a root, a function, a relation), so "Eqs. (34)-(35)" and "5.3-5.4" stay prose.

Two renderings of the same parse: :func:`mathtext` for the PDF and the images (matplotlib's
mathtext, each formula one ``$...$`` word without spaces, so that word wrapping never cuts
one: the report's pages, the titles and labels of ``glidecli simulate``'s figure) and
:func:`html` for the HTML (escaped prose, formulas as MathML, which Chromium renders).  A
writer, below the report and the simulation that both typeset with it.
"""
from __future__ import annotations

import html as _html
import re
from dataclasses import dataclass

GREEK = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "eps": "ε",
         "zeta": "ζ", "eta": "η", "theta": "θ", "kappa": "κ", "lambda": "λ", "mu": "μ",
         "nu": "ν", "xi": "ξ", "pi": "π", "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ",
         "chi": "χ", "psi": "ψ", "omega": "ω"}
TEX_GREEK = {v: "\\" + ("epsilon" if k == "eps" else k) for k, v in GREEK.items()}
FUNCTIONS = ("sin", "cos", "tan", "cot", "ln", "exp", "log10", "log", "Ei", "E1", "atan2",
             "arctan", "arcsin", "arccos")
TEX_FUNCTIONS = {"sin", "cos", "tan", "cot", "ln", "exp", "log", "arctan", "arcsin", "arccos"}
OPERATORS = {"->": ("\\rightarrow", "→"), "<<": ("\\ll", "≪"), ">>": ("\\gg", "≫"),
             "<=": ("\\leq", "≤"), ">=": ("\\geq", "≥"), "!=": ("\\neq", "≠"),
             "~": ("\\sim", "∼"), "=": ("=", "="), "<": ("<", "<"), ">": (">", ">"),
             "+": ("+", "+"), "-": ("-", "−"), "−": ("-", "−"), "/": ("/", "/"),
             "|": ("|", "|"), "(": ("(", "("), ")": (")", ")"), ",": (",", ","),
             "≈": ("\\approx", "≈"), "·": ("\\cdot", "·"), "+-": ("\\pm", "±"),
             "±": ("\\pm", "±"), "–": ("–", "–")}
STRONG_OPERATORS = {"->", "<<", ">>", "<=", ">=", "!=", "=", "~", "≈", "+-", "±"}
# Prose written as code: relations and arrows as their symbols; a range of two numbers, or of
# two equation numbers, with an en dash (12.3-15.8, Eqs. (34)-(35)); a negative number's sign
# as a minus (-30); a dash between words as an en dash; a negative zero as 0; typographic
# quotes and apostrophes.
PROSE = ((re.compile(r"<="), "≤"), (re.compile(r">="), "≥"), (re.compile(r"\+-"), "±"),
         (re.compile(r"->"), "→"), (re.compile(r"!="), "≠"),
         (re.compile(r"(?<![\w.,−-])(\d+(?:\.\d+)?)-(\d+(?:\.\d+)?)(?![\w.-])"), r"\1–\2"),
         (re.compile(r"(?<=\))-(?=\()"), "–"),
         (re.compile(r"(?<![\w.)\]])-(?=\d)"), "−"),
         (re.compile(r"(?<=[A-Za-z,;)]) - (?=[A-Za-z(]|$)"), " – "),
         (re.compile(r"(?<![\w.])[-−]0(?:\.0+)?(?![\d.])"), "0"),
         (re.compile(r"(?<=[A-Za-z])'(?=[A-Za-z])"), "’"),
         (re.compile(r'(?<![\w.,;:!?)])"(?=\S)'), "“"), (re.compile(r'(?<=\S)"'), "”"))
# A letter after a number and a space that is the number's unit (upright, not a symbol).
SIMPLE_UNITS = {"m", "s", "g"}
UNITS = ("kg/m^3", "kg/m^2", "m/s^2", "ft/s^2", "lb/ft^2", "s^2/ft", "m/s", "ft/s",
         "slug/ft^3", "slug/ft^2", "lbf/ft^2", "BTU/ft^2/s", "BTU/ft^2", "W/cm^2", "J/cm^2")
SUPERSCRIPTS = {"²": "2", "³": "3"}

_GREEK_WORD = "|".join(sorted(GREEK, key=len, reverse=True))
_GREEK_CHAR = "".join(TEX_GREEK)
_SUB = r"(?:\d+|_\{[^}]*\}|_[A-Za-z0-9]+(?:,[A-Za-z]+)?)"
_TOKEN = re.compile(
    r"(?P<unit>(?<![A-Za-z])(?:" + "|".join(re.escape(u) for u in UNITS) + r")(?![A-Za-z0-9^]))"
    r"|(?P<sqrt>(?:sqrt|√)\()"
    r"|(?P<func>(?<![A-Za-z_.])(?:" + "|".join(FUNCTIONS) + r")(?![A-Za-z0-9_]))"
    r"|(?P<ident>(?<![A-Za-z0-9_'’])(?:(?:" + _GREEK_WORD + r")" + _SUB + r"?"
    r"|[A-Za-z]" + _SUB + r"?)\*?(?![A-Za-z0-9_])"
    r"|[" + _GREEK_CHAR + r"](?:\d+|[a-z]{1,3}(?:,[a-z]+)?|_[A-Za-z0-9]+)?\*?)"
    r"|(?P<sup>\^(?:\([^()]*\)|-?\d+(?:\.\d+)?|[A-Za-z]\w*)|[²³])"
    r"|(?P<num>(?<![A-Za-z_])(?:\d{1,3}(?:,\d{3})+(?![\d])(?:\.\d+)?"
    r"|\d+(?:\.\d+)?(?:e[-+]?\d+)?)(?![A-Za-z_]))"
    r"|(?P<op>->|<<|>>|<=|>=|!=|\+-|[=<>+\-−/|~()≈·±–])"
    r"|(?P<space>[ \t]+)")


@dataclass(frozen=True)
class Atom:
    """One symbol of a formula: ``kind`` ident (``text`` its base, ``sub``, ``star``), func,
    num, op, unit, sqrt and sup (``inner``: a formula)."""
    kind: str
    text: str
    sub: str = ""
    star: bool = False
    inner: tuple[Atom, ...] = ()


def _ident(text):
    star = text.endswith("*")
    text = text.rstrip("*")
    m = re.fullmatch(r"(" + _GREEK_WORD + r"|[A-Za-z" + _GREEK_CHAR + r"])(.*)", text)
    assert m is not None, text
    base, sub = m.group(1), m.group(2)
    if len(base) > 1 and base in GREEK and not sub.startswith("_") and sub and \
            not sub.isdigit():
        base, sub = text[0], text[1:]     # not a Greek word after all
    return Atom("ident", GREEK.get(base, base), sub.lstrip("_").strip("{}"), star)


def _closing(text, start):
    """The index of the parenthesis closing the one just before ``start`` (or -1)."""
    depth = 1
    for k in range(start, len(text)):
        depth += {"(": 1, ")": -1}.get(text[k], 0)
        if depth == 0:
            return k
    return -1


def _tokens(text):
    """[(kind, Atom or None, source text)] of ``text``: a prose character ("prose", None, c),
    a space ("space", None, s)."""
    out: list[tuple[str, Atom | None, str]] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        kind = (m.lastgroup if m else None) or "prose"
        end = m.end() if m else pos + 1
        if kind == "sqrt":
            close = _closing(text, end)
            if close >= 0:
                out.append(("sqrt", Atom("sqrt", "", inner=_formula(text[end:close])),
                            text[pos:close + 1]))
                pos = close + 1
                continue
            kind = "prose"
        atom = _atom(kind, text[pos:end]) if kind not in ("prose", "space") else None
        out.append((kind, atom, text[pos:end]))
        pos = end
    return out


def _atom(kind, value):
    if kind == "ident":
        return _ident(value)
    if kind == "sup":
        body = SUPERSCRIPTS.get(value, value[1:])
        if body.startswith("(") and body.endswith(")"):
            body = body[1:-1]
        return Atom("sup", "", inner=_formula(body))
    return Atom(kind, value)


def _formula(text):
    """Every token of ``text`` as an Atom of one formula (prose characters kept as ops)."""
    return tuple(Atom("space", " ") if kind == "space" else atom or Atom("op", source)
                 for kind, atom, source in _tokens(text))


def _strong(kind, value):
    if value is None:
        return False
    if kind in ("sqrt", "sup", "func", "unit"):
        return True
    if kind == "ident":
        return value.text in TEX_GREEK or bool(value.sub) or value.star
    if kind == "num":
        return "e" in value.text          # 1e-07, a power of ten: typeset
    return kind == "op" and value.text in STRONG_OPERATORS


# A CSV column's name (or a spec key) named in prose: ASCII words joined by underscores, as
# docs/CSV.md spells the report's symbols out (gamma_star_deg, u_over_sqrt2C, xi_exact,
# h_ft), set in monospace by each format; a symbol with a subscript stays notation (K_L,
# eta_low, u_max, alpha_n, V_circ, C_D0, t_s): two underscores or more, or a last word of
# three lowercase letters or more that is not a subscript's, or a unit of length or angle
# (never a part of a path or a file name: small_spec0/small.yaml).
_NAME = re.compile(r"(?<![\w\\./-])[A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)+(?![\w(*/-]|\.\w)")
SUBSCRIPT_WORDS = {"max", "min", "low", "lim", "circ", "crit", "ref"}
NAME_UNITS = {"ft", "mi", "deg"}


def is_column_name(name):
    """Is ``name`` (one word with an underscore) a CSV column's name, not a symbol with a
    subscript?"""
    parts = name.split("_")
    last = parts[-1]
    return (len(parts) >= 3 or last in NAME_UNITS
            or (len(last) >= 3 and last.isalnum() and last == last.lower()
                and not last.isdigit() and last not in SUBSCRIPT_WORDS))


def parse(text):
    """``text`` as [("text", prose) | ("math", (Atom, ...)) | ("code", a column's name)]."""
    out: list[tuple[str, object]] = []
    text, start = str(text), 0
    for m in _NAME.finditer(text):
        if is_column_name(m.group()):
            out += _parse_notation(text[start:m.start()]) + [("code", m.group())]
            start = m.end()
    return _merged(out + _parse_notation(text[start:]))


def _parse_notation(text):
    """``text`` (no column name in it) as [("text", prose) | ("math", (Atom, ...))]."""
    tokens = _tokens(text)
    out: list[tuple[str, object]] = []
    k = 0
    while k < len(tokens):
        if tokens[k][0] in ("prose", "space"):
            out.append(("text", tokens[k][2]))
            k += 1
            continue
        j = k
        while j < len(tokens) and tokens[j][0] != "prose":
            j += 1
        out += _span(tokens[k:j])
        k = j
    return _merged(out)


def _span(run):
    """A run of symbols: a formula (its unbalanced parentheses and its spaces at the ends
    left out) if it holds a sure sign of mathematics, else prose."""
    lead: list[tuple[str, Atom | None, str]] = []
    trail: list[tuple[str, Atom | None, str]] = []
    while run and (run[0][0] == "space" or _unmatched(run, 0) or _dash(run)):
        lead.append(run.pop(0))
    while run and (run[-1][0] == "space" or _unmatched(run, -1) or _dangling(run)):
        trail.insert(0, run.pop())
    prose: list[tuple[str, object]] = [("text", t[2]) for t in lead]
    if run and any(_strong(kind, atom) for kind, atom, _ in run):
        prose.append(("math", _dressed(tuple(Atom("space", " ") if kind == "space" else atom
                                              for kind, atom, _ in run))))
    else:
        prose += [("text", t[2]) for t in run]
    return prose + [("text", t[2]) for t in trail]


def _is_unit(out, k):
    """Is the atom at ``k`` a letter of :data:`SIMPLE_UNITS` after a number and a space?"""
    a = out[k]
    return (a.kind == "ident" and not a.sub and not a.star and a.text in SIMPLE_UNITS
            and k >= 2 and out[k - 1].kind == "space" and out[k - 2].kind == "num")


def _is_range(out, k):
    """Is the atom at ``k`` a minus between two numbers written together (0.6-1)?"""
    return (out[k].kind == "op" and out[k].text in "-−" and 0 < k < len(out) - 1
            and out[k - 1].kind == "num" and out[k + 1].kind == "num")


def _is_negative_zero(out, k):
    """Is the atom at ``k`` the sign of a zero (-0.0)?"""
    return (out[k].kind == "op" and out[k].text in "-−" and k + 1 < len(out)
            and out[k + 1].kind == "num" and _zero(out[k + 1].text) and _unary(out, k))


def _dressed(atoms):
    """A formula's numbers dressed: a letter of :data:`SIMPLE_UNITS` after a number and a
    space as its unit (7200 m), the minus between two numbers written together (0.6-1) as the
    en dash of a range, a negative zero as 0 (its sign dropped, -0.0 written 0 as the prose
    writes it)."""
    out = list(atoms)
    for k, a in enumerate(out):
        if _is_unit(out, k):
            out[k] = Atom("unit", a.text)
        elif _is_range(out, k):
            out[k] = Atom("op", "–")
        elif _is_negative_zero(out, k):
            out[k + 1] = Atom("num", "0")
    return tuple(a for k, a in enumerate(out) if not _is_negative_zero(out, k))


def _zero(text):
    try:
        return float(text.replace(",", "")) == 0
    except ValueError:
        return False


def _dash(run):
    """A run opening with an operator and a space ("the report - K_B"): the prose's dash."""
    return run[0][0] == "op" and run[0][2] not in "(|" and len(run) > 1 and run[1][0] == "space"


def _dangling(run):
    """A run closing with an operator other than a bracket: it belongs to the prose."""
    return run[-1][0] == "op" and run[-1][2] not in ")|"


def _unmatched(run, index):
    """Is the parenthesis at ``index`` (0 or -1) of ``run`` one without its partner?"""
    kind, value, _ = run[index]
    if kind != "op" or value.text not in "()":
        return False
    texts = [source for k, _, source in run if k == "op"]
    opens, closes = texts.count("("), texts.count(")")
    return (value.text == "(" and opens > closes) or (value.text == ")" and closes > opens)


def mathtext_plain(atoms):
    """A formula as readable plain text (Unicode), for alt texts and prose fallbacks."""
    return "".join(_plain_atom(a) for a in atoms)


SUBSCRIPT_DIGITS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
SUPERSCRIPT_DIGITS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


def _plain_atom(a):
    if a.kind == "ident":
        sub = a.sub.translate(SUBSCRIPT_DIGITS) if a.sub.isdigit() else a.sub
        return a.text + sub + ("*" if a.star else "")
    if a.kind == "sqrt":
        return "√(" + mathtext_plain(a.inner) + ")"
    if a.kind == "sup":
        inner = mathtext_plain(a.inner)
        return inner.translate(SUPERSCRIPT_DIGITS) if inner.isdigit() else "^" + inner
    if a.kind == "num" and "e" in a.text:
        mantissa, power = _scientific(a.text)
        return (f"{mantissa} × " if mantissa else "") + "10" + power.translate(
            SUPERSCRIPT_DIGITS).replace("-", "⁻")
    return OPERATORS.get(a.text, (a.text, a.text))[1] if a.kind == "op" else a.text


def _scientific(text):
    """("3.88", "-5") of "3.88e-05": the mantissa ("" for 1) and the power of ten."""
    mantissa, _, power = text.partition("e")
    power = str(int(power))
    return ("" if float(mantissa) == 1 else mantissa), power


def prose(text):
    """Prose written as code typeset (:data:`PROSE`): ≤, ±, →, en dashes, no negative zero."""
    for pattern, symbol in PROSE:
        text = pattern.sub(symbol, text)
    return text


def _merged(parts):
    out: list[tuple[str, object]] = []
    for kind, value in parts:
        if kind == "text" and out and out[-1][0] == "text":
            out[-1] = ("text", str(out[-1][1]) + str(value))
        else:
            out.append((kind, value))
    return out


# --------------------------------------------------------------------------- mathtext (PDF)
def _tex_sub(sub):
    parts = []
    for part in sub.split(","):
        if len(part) > 1 and part.isalpha():
            parts.append("\\mathrm{" + part + "}")
        else:
            parts.append("".join(TEX_GREEK.get(c, c) for c in part))
    return ",".join(parts)


def _tex_atom(a):
    if a.kind == "ident":
        text = TEX_GREEK.get(a.text, a.text)
        text += "_{" + _tex_sub(a.sub) + "}" if a.sub else ""
        return text + ("^{*}" if a.star else "")
    if a.kind == "func":
        return ("\\" + a.text + "{}") if a.text in TEX_FUNCTIONS else _tex_function(a.text)
    if a.kind == "sqrt":
        return "\\sqrt{" + _tex(a.inner) + "}"
    if a.kind == "sup":
        return "^{" + _tex(a.inner) + "}"
    if a.kind == "unit":
        return "/".join(_tex_unit(part) for part in a.text.split("/"))
    if a.kind == "num":
        if "e" in a.text:
            mantissa, power = _scientific(a.text)
            return (mantissa + "\\times" if mantissa else "") + "10^{" + power + "}"
        return a.text.replace(",", "{,}")        # 20,900,000: no space after the commas
    if a.kind == "op":
        tex = OPERATORS.get(a.text, (_tex_char(a.text), ""))[0]
        # a command word (\approx) must not run into the next letter (\approxu)
        return tex + "{}" if tex[:1] == "\\" and tex[1:].isalpha() else tex
    return a.text


def _tex_function(name):
    m = re.fullmatch(r"([A-Za-z]+)(\d+)", name)
    return ("\\mathrm{" + m.group(1) + "}_{" + m.group(2) + "}" if m
            else "\\mathrm{" + name + "}")


def _tex_char(c):
    return TEX_GREEK.get(c, "\\" + c if c in "{}%#&$" else c)


def _tex_unit(part):
    name, _, power = part.partition("^")
    return "\\mathrm{" + name + "}" + ("^{" + power + "}" if power else "")


def _spaced(atoms, index):
    """Does the space at ``index`` of a formula separate two symbols (a product, a number
    and its unit), not an operator, which has its own spacing?"""
    before = atoms[index - 1] if index > 0 else None
    after = atoms[index + 1] if index + 1 < len(atoms) else None
    return (before is not None and after is not None and before.kind not in ("op", "func")
            and (after.kind not in ("op", "sup") or after.text == "("))


def _tex(atoms):
    return "".join(("\\," if _spaced(atoms, k) else "") if a.kind == "space" else _tex_atom(a)
                   for k, a in enumerate(atoms)).replace(" ", "")


def mathtext(text):
    """``text`` with each formula as a mathtext word ``$...$`` (no space inside); a literal
    dollar sign of the prose escaped."""
    out = []
    for kind, value in parse(text):
        if kind == "math":
            out.append("$" + _tex(value) + "$")
        elif kind == "code":         # monospace (mathtext's \mathtt), underscores escaped
            out.append(r"$\mathtt{" + str(value).replace("_", r"\_") + "}$")
        else:
            out.append(prose(str(value)).replace("$", r"\$"))
    return "".join(out)


# --------------------------------------------------------------------------- MathML (HTML)
def _mi(text):
    return f"<mi>{_html.escape(text)}</mi>"


def _ml_sub(sub):
    parts = [(_mi(p) if p.isalpha() else f"<mn>{p}</mn>" if p.isdigit() else
              "".join(_mi(c) if not c.isdigit() else f"<mn>{c}</mn>" for c in p))
             for p in sub.split(",")]
    return "<mrow>" + "<mo>,</mo>".join(parts) + "</mrow>"


def _ml_atom(a):
    if a.kind == "ident":
        base = _mi(a.text)
        if a.sub:
            base = f"<msub>{base}{_ml_sub(a.sub)}</msub>"
        return f"<msup>{base}<mo>*</mo></msup>" if a.star else base
    if a.kind == "func":
        m = re.fullmatch(r"([A-Za-z]+)(\d+)", a.text)
        return (f"<msub><mi>{m.group(1)}</mi><mn>{m.group(2)}</mn></msub>" if m
                else f"<mi>{a.text}</mi>")
    if a.kind == "num":
        if "e" in a.text:
            mantissa, power = _scientific(a.text)
            return ((f"<mn>{mantissa}</mn><mo>×</mo>" if mantissa else "")
                    + f"<msup><mn>10</mn><mn>{power.replace('-', '−')}</mn></msup>")
        return f"<mn>{a.text}</mn>"
    if a.kind == "unit":
        return "<mrow>" + "<mo>/</mo>".join(_ml_unit(p) for p in a.text.split("/")) + "</mrow>"
    if a.kind == "op":
        if a.text not in OPERATORS and a.text.isalnum():     # prose kept in a formula: 2W
            return "".join(f"<mn>{run}</mn>" if run.isdigit() else
                           "".join(_mi(c) for c in run) for run in re.findall(r"\d+|\D+", a.text))
        symbol = OPERATORS.get(a.text, ("", a.text))[1]
        return f"<mo>{_html.escape(symbol)}</mo>"
    return f"<mi>{_html.escape(a.text)}</mi>"


def _ml_unit(part):
    name, _, power = part.partition("^")
    base = f'<mi mathvariant="normal">{name}</mi>'
    return f"<msup>{base}<mn>{power}</mn></msup>" if power else base


def _unary(atoms, k):
    """Is the minus at ``k`` a sign (first, or after an operator other than a closing
    bracket), not a subtraction?"""
    before = [a for a in atoms[:k] if a.kind != "space"]
    return not before or (before[-1].kind == "op" and before[-1].text not in ")|")


def _mathml(atoms):
    out: list[str] = []
    skip = -1
    for k, a in enumerate(atoms):
        if k == skip:
            continue
        if a.kind == "op" and a.text in "-−" and _unary(atoms, k):
            after = atoms[k + 1] if k + 1 < len(atoms) else None
            if after is not None and after.kind == "num" and "e" not in after.text:
                out.append(f"<mn>−{after.text}</mn>")       # a sign, not a binary operator
                skip = k + 1
            else:
                out.append('<mo form="prefix">−</mo>')
            continue
        if a.kind == "space":
            if _spaced(atoms, k):
                out.append('<mspace width="0.2em"/>')
        elif a.kind == "sup":
            base = out.pop() if out else "<mrow></mrow>"
            out.append(f"<msup>{base}<mrow>{_mathml(a.inner)}</mrow></msup>")
        elif a.kind == "sqrt":
            out.append(f"<msqrt>{_mathml(a.inner)}</msqrt>")
        else:
            out.append(_ml_atom(a))
    return "".join(out)


def html(text):
    """``text`` as escaped HTML, each formula an inline MathML ``<math>`` element in a
    ``span.formula`` (which scrolls sideways when the formula is wider than the page)."""
    out = []
    for kind, value in parse(text):
        if kind == "math":
            out.append(f'<span class="formula"><math>{_mathml(value)}</math></span>')
        elif kind == "code":
            out.append(f"<code>{_html.escape(str(value))}</code>")
        else:
            out.append(_html.escape(prose(str(value)), quote=False))
    return "".join(out)


def plain(text):
    """``text`` with its formulas in readable Unicode (no markup): an alt text's."""
    return "".join(mathtext_plain(v) if k == "math" else str(v) if k == "code" else prose(str(v))
                   for k, v in parse(text))
