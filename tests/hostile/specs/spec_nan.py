import json
SPEC = json.loads('{"states": [], "initial": NaN}')
