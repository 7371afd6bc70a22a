"""The conventions module: the i, j, k table is the quaternion algebra."""
import itertools

from dqverify.conventions import (
    COMPONENTS,
    CONJUGATION_SIGNS_DQ,
    PSI_PRINTED_PATTERN,
    QUATERNION_TABLE,
    quaternion_product_sign,
)


def _mul(p, q):
    out = [0, 0, 0, 0]
    for a, b in itertools.product(range(4), repeat=2):
        sign, c = quaternion_product_sign(a, b)
        out[c] += sign * p[a] * q[b]
    return out


def _unit(k):
    return [1 if i == k else 0 for i in range(4)]


def test_hamilton_rules():
    i, j, k = _unit(1), _unit(2), _unit(3)
    minus_one = [-1, 0, 0, 0]
    assert _mul(i, i) == _mul(j, j) == _mul(k, k) == minus_one
    assert _mul(_mul(i, j), k) == minus_one


def test_table_is_associative():
    for a, b, c in itertools.product(range(4), repeat=3):
        x, y, z = _unit(a), _unit(b), _unit(c)
        assert _mul(_mul(x, y), z) == _mul(x, _mul(y, z))


def test_component_order_and_conjugation():
    assert COMPONENTS[0] == "st.1" and COMPONENTS[4] == "I.1" and len(COMPONENTS) == 8
    assert CONJUGATION_SIGNS_DQ == (1, -1, -1, -1, 1, -1, -1, -1)
    assert len(QUATERNION_TABLE) == 4


def test_printed_psi_pattern_is_left_multiplication():
    # Column s of the block pattern applied to q must be q * e_s.
    q = [2, 3, 5, 7]
    for s in range(4):
        column = [sign * q[c] for sign, c in (PSI_PRINTED_PATTERN[r][s] for r in range(4))]
        assert column == _mul(q, _unit(s))
