"""Setting or removing a value at a path inside a spec mapping (the mutations the fuzz and field tests make)."""

#: The value that removes the key at a path instead of setting it.
DELETE = object()


def set_at(spec, path, value) -> None:
    """Set ``spec[path[0]][path[1]]…`` to ``value`` in place (keys and list indices); :data:`DELETE` removes it."""
    target = spec
    for key in path[:-1]:
        target = target[key]
    if value is DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value
