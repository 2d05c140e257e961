"""(to be written: interp)"""

__all__: list[str] = []
