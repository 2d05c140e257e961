"""(to be written: rotation)"""

__all__: list[str] = []
