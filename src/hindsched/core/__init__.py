"""The core of hindsched: model, state, dynamics, interfaces, plugins and config.

Core imports no concrete solver and no concrete domain.
"""
