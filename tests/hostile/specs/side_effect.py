import pathlib
pathlib.Path('PWNED').touch()
SPEC = {'states': []}
