import json
raise RuntimeError('boom')
SPEC = json.loads('{}')
