"""A planning service for cell controllers: ``hindsched serve`` (JSON over HTTP, a live page).

Cells (a problem, its domain, a solver and a search kept between decisions) are
created, fed the controller's events in the vocabulary of ``plan --state``
(start, end, fail) and asked for the next joint action of the idle agents.
Every cell and event is stored in SQLite before it is acknowledged, so a
restarted server comes back with every cell as it was.
"""

from hindsched.service.app import create_app

__all__ = ["create_app"]
