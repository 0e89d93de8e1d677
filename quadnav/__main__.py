"""``python -m quadnav`` is the ``quadnav`` command."""

from quadnav.app.cli import main

if __name__ == "__main__":
    main()
