"""Pictures of episodes and the replay page, all read from trace records.

- :mod:`rhtn.viz.records`: read and check a trace (docs/trace-format.md).
- :mod:`rhtn.viz.painter`: the one painter, a tick as an RGB array.
- :mod:`rhtn.viz.images`: PNG and animated GIF files.
- :mod:`rhtn.viz.replay`: the self-contained HTML replay page.

numpy and Pillow are imported inside the functions that draw, so importing this
package (or :mod:`rhtn`) stays light.
"""
