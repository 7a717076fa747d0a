"""quatdyn's infrastructure: array input, optional extras, atomic result files, tables."""

__all__: list[str] = []
