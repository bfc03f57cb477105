"""Imported first by the process pools' fork server: it ends with the process that started
it, and so do the workers it forks (:func:`.lifeline.install_in_forkserver`)."""

from .lifeline import install_in_forkserver

install_in_forkserver()
