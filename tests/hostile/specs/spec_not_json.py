import json
SPEC = json.loads(open('/etc/hostname').read())
