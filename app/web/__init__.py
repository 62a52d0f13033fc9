"""The browser GUI of guidesim (``guidesim serve``): a Viser server around a paced simulation.

Threads: the sim thread (:mod:`app.web.pacer`) owns the :class:`~app.web.engine.SimEngine`
and is the only one that touches the simulation; GUI callbacks only enqueue
:mod:`app.web.commands`; the publisher (:mod:`app.web.server`) reads snapshots and updates
the scene (:mod:`app.web.scene`), the gizmos (:mod:`app.web.gizmos`), plots and status.
"""
