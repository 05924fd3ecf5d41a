"""Fuzzy rules written as text, parsed once into evaluators (thesis Table 4.4).

Grammar (case-sensitive keywords)::

    expression := term ("OR" term)*
    term       := factor ("AND" factor)*
    factor     := "NOT" factor | "(" expression ")" | number | name | call
    call       := function "(" expression ("," expression)* ")"

Names are percepts (fuzzy values, or raw values inside a function). Functions:
``LIN(v0, x, v1)`` (§4.1.4.3), ``ABOVE(x, a)`` and ``BELOW(x, a)`` (1 when x > a, resp.
x < a, else 0), ``MIN``/``MAX`` (AND/OR of several). No Python is evaluated: a rule
is text from a config file.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

from wbc.decision.fuzzy import clamp, fuzzy_and, fuzzy_not, fuzzy_or, lin
from wbc.exceptions import ConfigError

Percepts = Mapping[str, float]
Evaluator = Callable[[Percepts], float]

_TOKEN = re.compile(r"\s*(?:(?P<number>-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_]\w*)|"
                    r"(?P<symbol>[(),]))")
KEYWORDS = ("AND", "OR", "NOT")
FUNCTIONS: dict[str, tuple[int | None, Callable[..., float]]] = {
    "LIN": (3, lambda v0, x, v1: lin(v0, x, v1)),
    "ABOVE": (2, lambda x, a: 1.0 if x > a else 0.0),
    "BELOW": (2, lambda x, a: 1.0 if x < a else 0.0),
    "MIN": (None, lambda *values: fuzzy_and(*values)),
    "MAX": (None, lambda *values: fuzzy_or(*values)),
}


@dataclass(frozen=True)
class Rule:
    """A parsed rule: ``text``, the percept ``names`` it reads, and its evaluator."""

    text: str
    names: frozenset[str]
    evaluate: Evaluator

    def __call__(self, percepts: Percepts) -> float:
        return clamp(self.evaluate(percepts))


class _Parser:
    def __init__(self, text: str, where: str) -> None:
        self.text, self.where = text, where
        self.tokens: list[tuple[str, str, int]] = []
        position = 0
        while position < len(text):
            if text[position:].strip() == "":
                break
            match = _TOKEN.match(text, position)
            if match is None:
                self.fail(f"unexpected character {text[position:].strip()[0]!r}", position)
            kind = match.lastgroup
            self.tokens.append((kind, match.group(kind), match.start(kind)))
            position = match.end()
        self.index = 0
        self.names: set[str] = set()

    def fail(self, message: str, position: int | None = None):
        at = len(self.text) if position is None else position
        raise ConfigError(f"{self.where}: {message} at column {at + 1} of {self.text!r}")

    def peek(self) -> tuple[str, str, int] | None:
        return self.tokens[self.index] if self.index < len(self.tokens) else None

    def take(self, value: str | None = None) -> tuple[str, str, int]:
        token = self.peek()
        if token is None:
            self.fail(f"expected {value!r}" if value else "unexpected end")
        if value is not None and token[1] != value:
            self.fail(f"expected {value!r}, got {token[1]!r}", token[2])
        self.index += 1
        return token

    def parse(self) -> Evaluator:
        if not self.tokens:
            self.fail("empty rule")
        evaluator = self.expression()
        if self.peek() is not None:
            self.fail(f"unexpected {self.peek()[1]!r}", self.peek()[2])
        return evaluator

    def expression(self) -> Evaluator:
        terms = [self.term()]
        while self.peek() is not None and self.peek()[1] == "OR":
            self.take()
            terms.append(self.term())
        return terms[0] if len(terms) == 1 else (lambda p, t=tuple(terms): fuzzy_or(*(e(p) for e in t)))

    def term(self) -> Evaluator:
        factors = [self.factor()]
        while self.peek() is not None and self.peek()[1] == "AND":
            self.take()
            factors.append(self.factor())
        return factors[0] if len(factors) == 1 else (
            lambda p, f=tuple(factors): fuzzy_and(*(e(p) for e in f)))

    def factor(self) -> Evaluator:
        kind, value, position = self.take()
        if value == "NOT":
            inner = self.factor()
            return lambda p: fuzzy_not(inner(p))
        if value == "(":
            inner = self.expression()
            self.take(")")
            return inner
        if kind == "number":
            number = float(value)
            return lambda p: number
        if kind == "name" and value in FUNCTIONS:
            return self.call(value, position)
        if kind == "name" and value not in KEYWORDS:
            self.names.add(value)
            return lambda p: float(p[value])
        self.fail(f"unexpected {value!r}", position)

    def call(self, function: str, position: int) -> Evaluator:
        arity, body = FUNCTIONS[function]
        self.take("(")
        arguments = [self.raw_expression()]
        while self.peek() is not None and self.peek()[1] == ",":
            self.take()
            arguments.append(self.raw_expression())
        self.take(")")
        if arity is not None and len(arguments) != arity:
            self.fail(f"{function} takes {arity} arguments, got {len(arguments)}", position)
        return lambda p, a=tuple(arguments): body(*(e(p) for e in a))

    def raw_expression(self) -> Evaluator:
        """A function argument: a number, a raw percept, or a fuzzy expression."""
        return self.expression()


def parse_rule(text: str, where: str = "rule", known: Iterable[str] | None = None) -> Rule:
    """Parse ``text``; with ``known`` (percept names), an unknown name is a ConfigError."""
    if not isinstance(text, str | int | float):
        raise ConfigError(f"{where}: a rule must be text, got {type(text).__name__}")
    text = str(text)
    parser = _Parser(text, where)
    evaluator = parser.parse()
    if known is not None:
        known = set(known)
        unknown = sorted(parser.names - known)
        if unknown:
            raise ConfigError(f"{where}: unknown percept {unknown[0]!r} in {text!r} "
                              f"(percepts: {', '.join(sorted(known))})")
    return Rule(text, frozenset(parser.names), evaluator)
