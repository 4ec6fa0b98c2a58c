"""Allow ``python -m cobotgear_cli``."""

from cobotgear_cli.cli import main

if __name__ == "__main__":
    main()
