"""Writes JSON with innermost number lists on one line, so golden files stay readable."""
import json


def dumps(obj, indent=0):
    pad = ' ' * indent
    if isinstance(obj, dict):
        items = [f'{pad} {json.dumps(k, ensure_ascii=False)}: {dumps(v, indent + 1).lstrip()}' for k, v in obj.items()]
        return pad + '{\n' + ',\n'.join(items) + '\n' + pad + '}'
    if isinstance(obj, list) and obj and all(isinstance(x, list) for x in obj):
        return pad + '[\n' + ',\n'.join(dumps(x, indent + 1) for x in obj) + '\n' + pad + ']'
    return pad + json.dumps(obj, ensure_ascii=False)


def write(path, obj):
    with open(path, 'w', encoding='utf-8') as f:
        f.write(dumps(obj) + '\n')
