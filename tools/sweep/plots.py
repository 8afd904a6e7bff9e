"""plots.py: the pictures of a sweep (matplotlib, Agg): polar push-recovery map and basin map."""
import math

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def polar(path, push_map, plot, title):
    """Largest recovered magnitude per direction (one closed curve per group), every point dotted."""
    fig = plt.figure(figsize=(6.4, 6.4))
    ax = fig.add_subplot(projection='polar')
    ax.set_theta_zero_location('E')  # 0 degrees = +x (forward), 90 = +y (left)
    for g, lines in push_map.items():
        th = [math.radians(a) for a, _, _, _ in lines]
        r = [hi if hi is not None else 0.0 for _, hi, _, _ in lines]
        if len(th) > 1:
            th, r = th + th[:1], r + r[:1]
        label = 'largest recovered' + (' (%s = %s)' % (plot['group'], g) if plot.get('group') else '')
        ax.plot(th, r, '-o', lw=2, label=label)
    for g, lines in push_map.items():
        for a, _, _, pts in lines:
            for m, ok in pts:
                ax.plot(math.radians(a), m, '.', color='tab:green' if ok else 'tab:red', ms=5)
    ax.set_title('%s: %s recovered per %s\n(dots: green %s, red not)' %
                 (title, plot['radius'], plot['angle'], plot['success']), fontsize=10)
    ax.legend(loc='lower left', bbox_to_anchor=(-0.1, -0.12), fontsize=8)
    fig.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(fig)
    return path


def basin(path, cells, plot, title):
    """The mean value per (x, y) cell; cells with no successful job hatched grey."""
    xs = sorted({x for x, _ in cells})
    ys = sorted({y for _, y in cells})
    grid = [[float('nan')] * len(xs) for _ in ys]
    bad = []
    for (x, y), (v, s, _) in cells.items():
        i, j = ys.index(y), xs.index(x)
        if s > 0:
            grid[i][j] = v
        else:
            bad.append((x, y))
    fig, ax = plt.subplots(figsize=(7, 4.8))

    def edges(v):
        if len(v) == 1:
            return [v[0] - 0.5, v[0] + 0.5]
        mids = [(a + b) / 2 for a, b in zip(v, v[1:])]
        return [2 * v[0] - mids[0]] + mids + [2 * v[-1] - mids[-1]]
    ax.set_facecolor('0.85')
    m = ax.pcolormesh(edges(xs), edges(ys), grid, shading='flat', cmap='viridis')
    fig.colorbar(m, ax=ax, label=plot['value'])
    if bad:
        ax.plot([x for x, _ in bad], [y for _, y in bad], 'x', color='tab:red', ms=4, label='not recovered')
        ax.legend(loc='upper right', fontsize=8)
    ax.set_xlabel(plot['x'])
    ax.set_ylabel(plot['y'])
    ax.set_title('%s: %s (grey x: not recovered)' % (title, plot['value']), fontsize=10)
    fig.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(fig)
    return path
