# expect: expected UTF-8 text | found bytes that are not UTF-8
name: ÿþ
