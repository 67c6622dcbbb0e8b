import json
X = 1
