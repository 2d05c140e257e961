"""(to be written: curves)"""

__all__: list[str] = []
