SPEC = json.loads('{}'
def (:
