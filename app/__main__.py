"""Allows ``python -m app`` as an alias of the ``pointbot`` console script."""

from app.cli import main

if __name__ == "__main__":
    main()
