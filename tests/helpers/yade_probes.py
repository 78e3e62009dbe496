"""Source snippets shared by YADE probe scripts (tests/yade, run with conftest.run_yade_probe)."""
import textwrap

_FALLING_COLUMNS = '''
wall_mat = wall_material(spec, p, min(RADII))
add_walls_box((0, 0, 0), (0.02, 0.02, 0.06), wall_mat, 0.005)
# two columns of three spheres, gaps of 1 mm: contacts form while falling and on landing
centres, z = [], {0: 0.0, 1: 0.0}
for k, r in enumerate(RADII):
    col = k % 2
    z[col] += r + 0.001
    centres.append((0.0055 + 0.009 * col, 0.01, z[col]))
    z[col] += r
add_grains(spec, p, centres, RADII)
set_time_step(p)
'''


def falling_columns(indent=""):
    """Probe source: the suite's box floor (material id ``wall_mat``) and the spheres ``RADII`` in
    two columns above it, built from ``spec`` and params ``p`` with the scene builder (its names
    imported by the probe), the time step set; indented by ``indent`` to sit inside a block."""
    return textwrap.indent(_FALLING_COLUMNS, indent)
