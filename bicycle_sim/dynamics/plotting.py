"""The one plotting style of bicycle_sim's figures (ROS-free; matplotlib, imported lazily).

Used by ``analyze --plots`` (:mod:`bicycle_sim.recording.figures`, the IMU figure), ``eig
--plot`` (:mod:`bicycle_sim.dynamics.stability`), ``stability-map --plot``
(:mod:`bicycle_sim.dynamics.stability_map`), the sweep figure
(:mod:`bicycle_sim.sweep.figure`) and the scripts under ``docs/`` that draw the README's
figures.  It lives in the lowest layer that all of them import.

Draw inside :func:`style` (font sizes and line widths are read when artists are made), on a
:func:`figure` (matplotlib's object API: no pyplot state, safe in any thread), and write with
:func:`save`: PNG at :data:`DPI` dots per inch, or vector PDF or SVG by the file's suffix
(:data:`FORMATS`), without time stamps, so the same figure gives the same bytes.  Colours are
Okabe and Ito's (distinguishable with the common colour vision deficiencies); commanded values
are dashed, applied or computed ones solid; legends are opaque.
"""

import contextlib
import os

__all__ = ['COLORS', 'DPI', 'FORMATS', 'RC', 'check_format', 'figure', 'mark_time', 'save',
           'style']

#: Resolution of PNG output [dots per inch].
DPI = 200
#: The file formats :func:`save` writes (by the path's suffix).
FORMATS = ('png', 'pdf', 'svg')
#: Okabe-Ito colours by role.
COLORS = {'blue': '#0072B2', 'vermillion': '#D55E00', 'green': '#009E73',
          'orange': '#E69F00', 'sky': '#56B4E9', 'purple': '#CC79A7', 'yellow': '#F0E442',
          'black': '#000000', 'grey': '#7F7F7F', 'band': '#DDDDDD'}
#: The rcParams of every figure.
RC = {
    'font.size': 9.0, 'axes.titlesize': 10.0, 'axes.labelsize': 9.0,
    'xtick.labelsize': 8.0, 'ytick.labelsize': 8.0, 'legend.fontsize': 8.0,
    'figure.titlesize': 10.0, 'lines.linewidth': 1.4, 'lines.markersize': 5.0,
    'axes.grid': True, 'grid.linewidth': 0.5, 'grid.alpha': 0.4, 'axes.linewidth': 0.8,
    'axes.titlelocation': 'left', 'legend.framealpha': 1.0, 'legend.facecolor': 'white',
    'legend.edgecolor': '0.75', 'legend.fancybox': False,
    'mathtext.fontset': 'dejavusans', 'pdf.fonttype': 42, 'svg.fonttype': 'path',
    'savefig.dpi': DPI, 'figure.dpi': 100,
}


@contextlib.contextmanager
def style():
    """Context in which figures are drawn and saved with :data:`RC` (and the colour cycle)."""
    import matplotlib
    from matplotlib import cycler
    params = dict(RC)
    params['axes.prop_cycle'] = cycler(color=[COLORS[k] for k in (
        'blue', 'vermillion', 'green', 'orange', 'purple', 'sky', 'black')])
    with matplotlib.rc_context(params):
        yield


def figure(width, height, layout='constrained'):
    """A new matplotlib Figure of ``width`` x ``height`` inches (constrained layout; None for
    none, e.g. for 3-D axes, whose labels it can cut)."""
    from matplotlib.figure import Figure
    return Figure(figsize=(width, height), layout=layout)


def check_format(path):
    """The format of an output file from its suffix (one of :data:`FORMATS`); ValueError
    naming the file and the allowed suffixes otherwise."""
    suffix = os.path.splitext(str(path))[1].lower().lstrip('.')
    if suffix not in FORMATS:
        raise ValueError(f'{path}: a figure is written as .png, .pdf or .svg, not '
                         f'{("." + suffix) if suffix else "a file without a suffix"}')
    return suffix


def save(fig, path, error=ValueError):
    """Write ``fig`` to ``path`` (PNG at :data:`DPI`, PDF or SVG, by the suffix).

    ``error``: the exception class raised, naming the file, when it cannot be written.
    """
    fmt = check_format(path)
    metadata = {'png': {'Software': 'bicycle_sim'},
                'pdf': {'Creator': 'bicycle_sim', 'Producer': None, 'CreationDate': None},
                'svg': {'Creator': 'bicycle_sim', 'Date': None}}[fmt]
    tight = {} if fig.get_layout_engine() is not None else {'bbox_inches': 'tight',
                                                            'pad_inches': 0.1}
    try:
        with style():
            fig.savefig(path, format=fmt, dpi=DPI, metadata=metadata, **tight)
    except OSError as exc:
        raise error(f'cannot write {path}: {exc.strerror or exc}') from None


def mark_time(ax, time, text=None, color=None):
    """A vertical dotted line at ``time`` on ``ax`` (a fall, an event), with ``text`` at the
    top of the axes if given."""
    color = color or COLORS['vermillion']
    ax.axvline(time, color=color, lw=1.0, ls=':', zorder=3)
    if text:
        ax.annotate(text, (time, 1.0), xycoords=('data', 'axes fraction'), xytext=(-3, -3),
                    textcoords='offset points', ha='right', va='top', color=color,
                    fontsize=7.5, bbox={'boxstyle': 'square,pad=0.15', 'fc': 'white',
                                        'ec': 'none', 'alpha': 0.85})
