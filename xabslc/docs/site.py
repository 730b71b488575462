class DocsError(Exception):
    pass


def write_site(*a):
    pass
