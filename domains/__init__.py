"""egtakit's built-in domain plugins (a simulator and its roles), one package per domain.

Each registers through the ``egta`` entry-point group, exactly as a third-party
package would. The collaborative-transport domain of the paper is the first
(issue 3).
"""
