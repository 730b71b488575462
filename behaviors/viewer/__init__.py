"""The match viewer: a match log shown in the browser, with each robot's behaviour beside the
field (``python -m behaviors view LOG``).

- :mod:`behaviors.viewer.loader` turns a log into the page's data, whole or as it grows;
- :mod:`behaviors.viewer.docs` finds the ``xabslc --doc`` pages of options, states and basic
  behaviours;
- :mod:`behaviors.viewer.page` builds the HTML page (served, or one self-contained file);
- :mod:`behaviors.viewer.server` serves it on 127.0.0.1;
- :mod:`behaviors.viewer.command` is the ``view`` command;
- ``static/`` holds the page's script, style and skeleton (plain JavaScript, no build step).
"""
