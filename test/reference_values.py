"""Published numbers the tests compare against (copied here: a clone has no ../shared).

Source: Meijaard, Papadopoulos, Ruina, Schwab (2007), "Linearized dynamics equations for the
balance and steer of a bicycle: a benchmark and review", Proc. R. Soc. A 463:1955-1982,
Table 2 (eigenvalues of the benchmark bicycle) and section 4 (weave and capsize speeds), as
transcribed in hazelnusse/libbicycle src/tests/benchmark_eigenvalues.h and
moorepants/DynamicistToolKit dtk/bicycle.py.  The castering eigenvalue at 7 m/s is given
there as -18.15788466125262; a high-precision recomputation gives -18.15788466125202, so tests
allow ~1e-12 at that entry.

The seed values are what the PyDy Carvallo-Whipple example prints for its state derivative
at its initial state (benchmark bicycle, 4.6 m/s, roll rate 0.5 rad/s, upright).
"""

WEAVE_SPEED = 4.29238253634111  # m/s
CAPSIZE_SPEED = 6.02426201538837  # m/s

#: speed [m/s] -> the four eigenvalues [1/s] of Table 2 (weave pairs as complex numbers).
TABLE2_EIGENVALUES = {
    0: [
        3.13164324790656,
        5.53094371765393,
        -3.13164324790656,
        -5.53094371765393,
    ],
    1: [
        -7.11008014637442,
        -3.13423125066578,
        (3.5269617099007+0.8077402751993j),
        (3.5269617099007-0.8077402751993j),
    ],
    2: [
        -8.67387984831735,
        -3.07158645641514,
        (2.68234517512745+1.68066296590675j),
        (2.68234517512745-1.68066296590675j),
    ],
    3: [
        -10.3510146724592,
        -2.63366137253667,
        (1.70675605663975+2.31582447384325j),
        (1.70675605663975-2.31582447384325j),
    ],
    4: [
        -12.1586142657645,
        -1.42944427361326,
        (0.41325331521125+3.07910818603206j),
        (0.41325331521125-3.07910818603206j),
    ],
    5: [
        -14.07838969279822,
        -0.32286642900409,
        (-0.77534188219585+4.46486771378823j),
        (-0.77534188219585-4.46486771378823j),
    ],
    6: [
        -16.0853712309803,
        -0.0040669007697,
        (-1.52644486584142+5.87673060598709j),
        (-1.52644486584142-5.87673060598709j),
    ],
    7: [
        -18.15788466125262,
        0.10268170574766,
        (-2.13875644258362+7.19525913329805j),
        (-2.13875644258362-7.19525913329805j),
    ],
    8: [
        -20.27940894394569,
        0.14327879765713,
        (-2.69348683581097+8.46037971396931j),
        (-2.69348683581097-8.46037971396931j),
    ],
    9: [
        -22.43788559040858,
        0.15790184030917,
        (-3.21675402252485+9.69377351531791j),
        (-3.21675402252485-9.69377351531791j),
    ],
    10: [
        -24.62459635017404,
        0.16105338653172,
        (-3.72016840437287+10.90681139476287j),
        (-3.72016840437287-10.90681139476287j),
    ],
}

#: The seed's printed derivative (9 significant digits) of its states in PyDy's order
#: q1, q2, q3, q4, q7, q5, u4, u6, u7, u1, u2, u3, u5, u8.  q1' = 4.6 and u1' = u2' = 0 come
#: from the seed's contact-point defect and are not physical; the other entries are.
SEED_STATE_ORDER = ('q1', 'q2', 'q3', 'q4', 'q7', 'q5', 'u4', 'u6', 'u7', 'u1', 'u2', 'u3', 'u5',
                    'u8')
SEED_DERIVATIVE = (4.6, 0.0, 0.0, 0.5, 0.0, 0.0, -2.42701635e-01, 1.86020828e-14,
                   8.45665204e+00, -0.0, -0.0, 6.30804237e-01, -6.77562581e-15, 1.59446424e-14)

#: Canonical linear model of the benchmark bicycle (Meijaard et al. 2007, eqs. (A 21)-(A 24)):
#: M q'' + v C1 q' + (g K0 + v^2 K2) q = f, q = (roll, steer), benchmark axes (x forward,
#: y right, z down), the same signs as Moore's roll q4 and steer q7.
M = [[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]]
C1 = [[0.0, 33.86641391492494], [-0.85035641456978, 1.6854039739756]]
K0 = [[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]]
K2 = [[0.0, 76.59734589573222], [0.0, 2.65431523794604]]
